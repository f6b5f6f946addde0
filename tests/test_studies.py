"""Parameter studies: the study tables are checked
with one clear error; a study recomputes only what its variants change."""

from __future__ import annotations

import pytest
import yaml

from rollnoise import studies, study_tables
from rollnoise.config import ConfigError
from workflow_helpers import ROOT, TINY, dry_run, snakemake


@pytest.fixture
def config():
    return yaml.safe_load((ROOT / "config/config.yaml").read_text())


def _table(tmp_path, text, name="s"):
    path = tmp_path / f"{name}.tsv"
    path.write_text(text.replace("|", "\t"))
    return path


def test_shipped_studies_load(config):
    for name in ("pad_stiffness", "web_thickness"):
        s = studies.load_study(ROOT / f"config/studies/{name}.tsv", config,
                               ROOT / "config/wheels")
        assert len(s.variants) >= 2
    pad = studies.load_study(ROOT / "config/studies/pad_stiffness.tsv", config,
                             ROOT / "config/wheels")
    assert pad.changes("paper_250MN") == {}           # the paper's values: shares everything
    assert pad.changes("soft_100MN")["track.vertical.pad_stiffness"] == 1.0e+8
    web = studies.load_study(ROOT / "config/studies/web_thickness.tsv", config,
                             ROOT / "config/wheels")
    assert web.changes("web_28mm") == {}              # the profile's own thickness
    assert web.changes("web_22mm") == {"wheel.straight_web.dimensions.web_thickness": 0.022}


def test_variant_config_overrides_without_touching_the_base(config):
    before = yaml.safe_dump(config)
    vc = studies.variant_config(config, {"track.vertical.pad_stiffness": 1.0e+9})
    assert vc["track"]["vertical"]["pad_stiffness"] == 1.0e+9
    assert vc["track"]["lateral"] == config["track"]["lateral"]
    assert yaml.safe_dump(config) == before


@pytest.mark.parametrize(("text", "needles"), [
    ("variant|track.vertical.pad_stiffness\na|1.0e+8\na|2.0e+8\n",
     ["line 3", "duplicate variant name 'a'"]),
    ("variant|track.vertical.pad_stifness\na|1.0e+8\n",
     ["track.vertical.pad_stifness", "pad_stifness", "pad_stiffness"]),
    ("variant|tracks.vertical.pad_stiffness\na|1.0e+8\n", ["tracks", "allowed", "track"]),
    ("variant|wheel.straight_web.dimensions.web_thicknes\na|0.02\n",
     ["web_thicknes", "web_thickness"]),
    ("variant|wheel.no_wheel.dimensions.web_thickness\na|0.02\n", ["no_wheel", "straight_web"]),
    ("variant|track.vertical.pad_stiffness\na|stiff\n", ["line 2", "'stiff' is not a number"]),
    ("variant|track.vertical\na|1.0\n", ["whole section", "pad_stiffness"]),
    ("name|track.vertical.pad_stiffness\na|1.0\n", ["first column must be 'variant'"]),
    ("variant|track.vertical.pad_stiffness\na b|1.0\n", ["'a b'", "allowed"]),
])
def test_bad_tables_give_one_clear_error(tmp_path, config, text, needles):
    path = _table(tmp_path, text)
    with pytest.raises(ConfigError) as err:
        studies.load_study(path, config, ROOT / "config/wheels")
    message = str(err.value)
    assert message.startswith(str(path)) and "\n" not in message
    for needle in needles:
        assert needle in message, message


@pytest.mark.workflow
@pytest.mark.slow
def test_studies_recompute_only_what_variants_change(tiny_study):
    repo, _ = tiny_study   # main study built: anything shared must not be scheduled
    jobs = dry_run(repo, "studies", "--configfile", TINY)
    by_rule = {}
    for j in jobs:
        by_rule.setdefault(j.rule, []).append(j)
    assert all(j.rule.startswith("study_") or j.rule == "studies" for j in jobs), \
        sorted(by_rule)
    # pad stiffness: only the responses (which evaluate the track themselves) and what follows;
    # web thickness: wheel stages of 'thin' only
    assert "study_track" not in by_rule, by_rule["study_track"]
    for rule in ("study_profile", "study_mesh", "study_matrices", "study_modes"):
        assert [(j.wildcards["study"], j.wildcards["variant"]) for j in by_rule[rule]] == \
            [("web_thickness", "thin")], rule
    # responses only where a variant changes them: one rule per such variant, named after it
    responses = [j for j in jobs if j.rule.startswith("study_response")]
    assert {(j.wildcards["study"], j.wildcards["variant"]) for j in responses} \
        == {("pad_stiffness", "soft"), ("pad_stiffness", "stiff"), ("web_thickness", "thin"),
            ("radiation_model", "modal")}
    assert all(j.rule == f"study_response_{j.wildcards['study']}_{j.wildcards['variant']}"
               for j in responses)
    # the radiation model is not a BEM parameter: the modal variant reuses the main radiation.nc
    assert [j.wildcards["variant"] for j in by_rule["study_radiation"]] == ["thin"]
    # every variant that reruns a response or a wheel's sound power gets its own totals; the
    # rail's BEM is the main study's (no variant changes the rail profile)
    assert {(j.wildcards["study"], j.wildcards["variant"]) for j in by_rule["study_total_swl"]} \
        == {("pad_stiffness", "soft"), ("pad_stiffness", "stiff"), ("web_thickness", "thin"),
            ("radiation_model", "modal")}
    assert all("results/rail_radiation.nc" in j.input for j in by_rule["study_total_swl"])
    snakemake(repo, "-c2", "studies", "--configfile", TINY)
    for name in ("pad_stiffness", "web_thickness", "radiation_model"):
        table = (repo / f"results/studies/{name}/comparison.csv").read_text().splitlines()
        variants = {line.split(",")[0] for line in table[1:]}
        rows = (repo / f"tests/data/tiny/studies/{name}.tsv").read_text().splitlines()[1:]
        assert variants == {row.split("\t")[0] for row in rows}
        assert (repo / f"results/studies/{name}/figures/comparison.png").stat().st_size > 0
    assert not (repo / "results/studies/web_thickness/base").exists()   # shares the main study
    import pandas as pd
    import xarray as xr
    bands = pd.read_csv(repo / "results/studies/radiation_model/bands.csv")
    assert set(bands["variant"]) == {"efficiency", "modal"}
    assert set(bands["speed_kmh"]) == {100.0, 200.0}          # the tiny study's speeds
    reference = bands[bands["variant"] == "efficiency"]
    assert (reference["difference_db"] == 0).all()
    # the comparison holds the wheel's and the total's LWA of every variant
    pad = pd.read_csv(repo / "results/studies/pad_stiffness/comparison.csv")
    assert set(pad["source"]) == {"wheel", "rail", "sleeper", "total"}
    for variant in ("soft", "stiff"):
        own = pad[(pad.variant == variant) & (pad.source == "total")]
        total = xr.open_dataset(repo / f"results/studies/pad_stiffness/{variant}/total_swl.nc")
        lwa = total["lwa"].sel(wheel="straight_web", source="total")
        for row in own.itertuples():
            assert abs(row.lwa_db - float(lwa.sel(model=row.model, speed_kmh=row.speed_kmh))) \
                < 1e-5
    stiff = pad[(pad.variant == "stiff") & (pad.source == "total")]
    assert stiff["difference_db"].abs().min() > 0      # a pad change reaches the total
    modal = bands[bands["variant"] == "modal"]
    assert modal["difference_db"].abs().max() > 0            # exact radiation differs
    assert modal["difference_db"].notna().all()


@pytest.mark.workflow
def test_radiation_model_study_reuses_the_bem(tiny_study):
    import shutil

    repo, _ = tiny_study
    shutil.rmtree(repo / "results/studies/radiation_model", ignore_errors=True)
    jobs = dry_run(repo, "results/studies/radiation_model/comparison.csv", "--configfile", TINY)
    rules = {j.rule for j in jobs}
    # after the main study: the modal responses (with cross-spectra), their SWL, their totals
    # and the table
    assert rules <= {"study_response_radiation_model_modal", "study_swl", "study_total_swl",
                     "study_table"}, rules
    assert {j.wildcards["variant"] for j in jobs if j.rule.startswith("study_response")} \
        == {"modal"}


@pytest.mark.workflow
def test_bad_study_table_stops_the_workflow(tiny_study):
    repo, _ = tiny_study
    bad = repo / "bad_studies"
    bad.mkdir(exist_ok=True)
    (bad / "dup.tsv").write_text("variant\ttrack.vertical.pad_stiffness\na\t1.0e+8\na\t2e+8\n")
    proc = snakemake(repo, "-n", "--configfile", TINY, "--config", "studies_dir=bad_studies",
                     check=False)
    text = proc.stdout + proc.stderr
    assert proc.returncode != 0
    lines = [line for line in text.splitlines() if "duplicate variant name 'a'" in line]
    assert len(lines) == 1 and lines[0].startswith("bad_studies/dup.tsv, line 3"), text
    (bad / "dup.tsv").write_text("variant\ttrack.vertical.pad_stiffness\na\t-1.0e+8\n")
    proc = snakemake(repo, "-n", "--configfile", TINY, "--config", "studies_dir=bad_studies",
                     check=False)
    text = proc.stdout + proc.stderr
    assert proc.returncode != 0
    assert "bad_studies/dup.tsv, line 2, variant a: track.vertical.pad_stiffness" in text, text
    # categorical values are checked against the schema's allowed values
    (bad / "dup.tsv").write_text("variant\tradiation.model\n# exact radiation\nexact\tmodal\n"
                                 "wrong\tbogus\n")
    proc = snakemake(repo, "-n", "--configfile", TINY, "--config", "studies_dir=bad_studies",
                     check=False)
    text = proc.stdout + proc.stderr
    lines = [line for line in text.splitlines() if "bogus" in line]
    assert proc.returncode != 0 and len(lines) == 1, text
    assert lines[0].startswith("bad_studies/dup.tsv, line 4, variant wrong: radiation.model = "
                               "'bogus' is not allowed; allowed: efficiency, modal"), lines


def test_compare_swl_keeps_model_and_speed():
    import numpy as np
    import xarray as xr

    lwa = xr.DataArray(np.array([[90.0, 95.0], [91.0, 96.0]]), dims=("model", "speed_kmh"),
                       coords={"model": ["eulerian", "nonrotating"], "speed_kmh": [100., 200.]})
    table = study_tables.compare_swl({("soft", "w"): xr.Dataset({"lwa": lwa}),
                                 ("stiff", "w"): xr.Dataset({"lwa": lwa + 1})})
    assert list(table.columns) == ["variant", "wheel", "model", "speed_kmh", "lwa_db"]
    row = table[(table.variant == "stiff") & (table.model == "nonrotating")
                & (table.speed_kmh == 200.0)]
    assert row["lwa_db"].item() == 97.0


def test_compare_swl_adds_the_total_sources():
    import numpy as np
    import xarray as xr

    lwa = xr.DataArray(np.array([[90.0, 95.0], [91.0, 96.0]]), dims=("model", "speed_kmh"),
                       coords={"model": ["eulerian", "nonrotating"], "speed_kmh": [100., 200.]})
    sources = ["wheel", "rail", "sleeper", "total"]
    tot = xr.DataArray(np.stack([lwa + k for k in range(4)], axis=-1)[None],
                       dims=("wheel", "model", "speed_kmh", "source"),
                       coords={"wheel": ["w"], "model": lwa["model"],
                               "speed_kmh": lwa["speed_kmh"], "source": sources})
    table = study_tables.compare_swl({("soft", "w"): xr.Dataset({"lwa": lwa}),
                                 ("stiff", "w"): xr.Dataset({"lwa": lwa + 1})}, "soft",
                                {"soft": xr.Dataset({"lwa": tot}),
                                 "stiff": xr.Dataset({"lwa": tot + 2})})
    assert list(table.columns) == ["variant", "wheel", "source", "model", "speed_kmh",
                                   "lwa_db", "difference_db"]
    assert set(table["source"]) == set(sources)
    stiff = table[table.variant == "stiff"].set_index(["source", "model", "speed_kmh"])
    assert stiff.loc[("wheel", "nonrotating", 200.0), "difference_db"] == 1.0
    assert stiff.loc[("total", "nonrotating", 200.0), "lwa_db"] == 96.0 + 3 + 2
    assert stiff.loc[("total", "nonrotating", 200.0), "difference_db"] == 2.0


def _tiny_config():
    return studies.merge_profile(yaml.safe_load((ROOT / "config/config.yaml").read_text()),
                      yaml.safe_load((ROOT / TINY).read_text()))


def _plan():
    config = _tiny_config()
    loaded = {name: studies.load_study(ROOT / f"tests/data/tiny/studies/{name}.tsv", config,
                                       ROOT / "tests/data/tiny/wheels")
              for name in ("pad_stiffness", "web_thickness", "radiation_model")}
    return studies.StudyPlan(config, loaded, "results")


def test_a_variant_recomputes_the_stages_whose_slice_it_changes():
    """The plan follows the stages' config slices (rollnoise.slices): the very functions the
    stage rules pass as params, so a variant and its rule can never disagree."""
    plan = _plan()
    wheel = "straight_web"

    def recomputed(study, variant):
        return {stage for stage in studies.STUDY_STAGES
                if plan.touches(study, variant, stage, None if stage in
                                ("track", "roughness", "contact_filter", "rail_radiation",
                                 "total_swl") else wheel)}

    assert recomputed("pad_stiffness", "soft") == {"track", "response", "swl", "total_swl"}
    assert recomputed("web_thickness", "thin") == {"profile", "mesh", "matrices", "modes",
                                                    "rigid_body", "radiation", "response", "swl",
                                                    "total_swl"}
    assert recomputed("web_thickness", "base") == set()           # equals the main study
    # the radiation model is no BEM value: the modal variant reuses the main radiation.nc
    assert recomputed("radiation_model", "modal") == {"response", "swl", "total_swl"}
    assert plan.path("radiation", "radiation_model", "modal", wheel) == \
        f"results/{wheel}/radiation.nc"
    assert plan.path("modes", "web_thickness", "thin", wheel) == \
        f"results/studies/web_thickness/thin/{wheel}/modes.nc"
    assert plan.path("profile", None, None, wheel) == f"tests/data/tiny/wheels/{wheel}.yaml"


def test_a_variant_computes_the_responses_of_the_wheels_it_compares_only():
    """The shipped studies on the default config: the modal-radiation variant leaves out the
    wheelset, which borrows the webs' efficiencies (its sound power is not compared, so its
    modal responses would be read by nothing); a track variant recomputes every wheel."""
    config = yaml.safe_load((ROOT / "config/config.yaml").read_text())
    loaded = {name: studies.load_study(ROOT / f"config/studies/{name}.tsv", config,
                                       ROOT / "config/wheels")
              for name in ("radiation_model", "pad_stiffness")}
    plan = studies.StudyPlan(config, loaded, "results")
    wheels = config["study"]["wheels"]
    assert plan.touches("radiation_model", "modal", "response", "wheelset")
    assert plan.response_wheels("radiation_model", "modal", wheels) == \
        [w for w in wheels if w != "wheelset"]
    assert plan.response_wheels("pad_stiffness", "soft_100MN", wheels) == wheels
    assert plan.response_wheels("radiation_model", "efficiency", wheels) == []


@pytest.mark.workflow
def test_the_modal_variant_of_the_default_study_plans_no_wheelset_response(tmp_path):
    """Dry run of the shipped radiation-model study on the default config: the modal
    variant's response jobs write the webs' files only."""
    from workflow_helpers import copy_repo

    repo = copy_repo(tmp_path)
    jobs = dry_run(repo, "results/studies/radiation_model/comparison.csv")
    outputs = [o for j in jobs if j.rule == "study_response_radiation_model_modal"
               for o in j.output]
    assert len(outputs) == 2 * 50
    assert not [o for o in outputs if "/wheelset/" in o]


def test_a_changed_slice_value_is_seen_by_the_plan():
    """Any value a stage's slice holds (here one the study tables do not name) makes a
    variant recompute the stage: nothing is listed twice."""
    from rollnoise.slices import SLICES

    plan = _plan()
    study = studies.Study("s", "s.tsv", {"v": {"harmonics.max": 3}},
                          {"v": {"harmonics.max": 3}}, {"v": 2})
    plan = studies.StudyPlan(plan.base, {"s": study})
    assert SLICES["modes"](plan.config("s", "v"), "w") != SLICES["modes"](plan.base, "w")
    assert plan.touches("s", "v", "modes", "w") and plan.touches("s", "v", "radiation", "w")
    assert not plan.touches("s", "v", "mesh", "w")


def test_every_stage_rule_takes_its_params_from_the_slices():
    import re

    from rollnoise.slices import SLICES

    text = "\n".join(p.read_text() for p in (ROOT / "workflow/rules").glob("*.smk"))
    # config_slice: the job's wheel; config_slices: per wheel of a job over several wheels
    used = re.findall(r"config_slices?=(.*),", text)
    form = r'stage_slices?\("(\w+)"(?:, \w+)?\)'
    assert used and all(re.fullmatch(form, u) for u in used), used
    assert {re.fullmatch(form, u).group(1) for u in used} == set(SLICES)
