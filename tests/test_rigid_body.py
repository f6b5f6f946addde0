"""Rigid-body mass and inertia of an axisymmetric mesh (rollnoise.fe.rigid_body_properties)
against the closed form of a stepped solid shaft, and their use as the wheelset rigid body of
the hub-clamped wheels."""

import numpy as np
import pytest

from ring_modes import ring_modes
from rollnoise import fe, geometry, mesh, mobility

RHO = 7850.0


def stepped_shaft(r1=0.09, l1=0.40, r2=0.06, l2=0.25):
    """Profile of a solid shaft: radius r1 over 0 ≤ z ≤ l1, r2 over l1 ≤ z ≤ l1 + l2."""
    pts = [(0.0, 0.0), (r1, 0.0), (r1, l1), (r2, l1), (r2, l1 + l2), (0.0, l1 + l2)]
    tags = ["hub", "hub", "hub", "hub", "hub", "axis"]
    return geometry.Profile.from_polygon(pts, edge_tags=tags, name="stepped_shaft")


def stepped_shaft_reference(r1=0.09, l1=0.40, r2=0.06, l2=0.25, rho=RHO):
    """Mass, centre and inertias of two solid cylinders: I_t = Σ m_i(3r_i² + L_i²)/12 + m_i d_i²
    about the transverse axis through the common centre of mass, I_z = Σ m_i r_i²/2."""
    m = rho * np.pi * np.array([r1**2 * l1, r2**2 * l2])
    zi = np.array([l1 / 2, l1 + l2 / 2])
    r, L = np.array([r1, r2]), np.array([l1, l2])
    zc = m @ zi / m.sum()
    return {"mass": m.sum(), "centre_z": zc, "spin_inertia": m @ r**2 / 2,
            "transverse_inertia": m @ ((3 * r**2 + L**2) / 12 + (zi - zc) ** 2)}


@pytest.mark.parametrize("max_size", [0.05, 0.02])
def test_rigid_body_of_a_stepped_shaft_mesh(max_size):
    ds = mesh.build_mesh(stepped_shaft(), max_size=max_size)
    got = fe.rigid_body_properties(ds, RHO)
    ref = stepped_shaft_reference()
    for key, value in ref.items():
        assert got[key] == pytest.approx(value, rel=1e-10), key
    # the inertia is about the centre of mass: about the shaft's end (z = 0) it is larger by
    # M z_c², which the check would see
    assert ref["centre_z"] ** 2 * ref["mass"] > 1e-3 * ref["transverse_inertia"]


def test_rigid_body_terms_record_their_source():
    body = fe.rigid_body_dataset(mesh.build_mesh(stepped_shaft(), max_size=0.05), RHO,
                                 source="results/shaft/mesh.nc")
    ref = stepped_shaft_reference()
    base = {"mass": None, "roll_inertia": None, "contact_half_spacing": 0.75}
    terms = mobility.rigid_body_terms(base, body)
    assert terms["mass"] == pytest.approx(ref["mass"], rel=1e-10)
    assert terms["roll_inertia"] == pytest.approx(ref["transverse_inertia"], rel=1e-10)
    assert terms["source"] == "wheelset mesh results/shaft/mesh.nc"
    override = mobility.rigid_body_terms({**base, "mass": 1300.0, "roll_inertia": 500.0})
    assert (override["mass"], override["roll_inertia"], override["source"]) == \
        (1300.0, 500.0, "config")
    mixed = mobility.rigid_body_terms({**base, "mass": 1300.0}, body)
    assert mixed["source"] == "mass: config; roll_inertia: wheelset mesh results/shaft/mesh.nc"
    with pytest.raises(ValueError, match="roll_inertia is null"):
        mobility.rigid_body_terms({**base, "mass": 1300.0})
    # the mobility dataset records the terms it used
    modes = ring_modes(n_max=2)
    mob = mobility.wheel_mobility(modes, 100.0, models=["nonrotating"], rigid_body=terms)
    assert mob.attrs["rigid_body_source"] == terms["source"]
    assert (mob.attrs["rigid_body_mass"], mob.attrs["rigid_body_roll_inertia"]) == \
        (terms["mass"], terms["roll_inertia"])
    np.testing.assert_allclose(mob["rigid_body_inverse_mass"].values[0, 0],
                               1 / terms["mass"] + 0.75**2 / terms["roll_inertia"], rtol=1e-14)
    assert mobility.wheel_mobility(modes, 100.0, models=["nonrotating"]).attrs[
        "rigid_body_source"] == "none"


# --- workflow: the hub-clamped wheels' mobility depends on the wheelset mesh -----------------

@pytest.fixture(scope="module")
def fresh_repo(tmp_path_factory):
    from workflow_helpers import copy_repo

    return copy_repo(tmp_path_factory.mktemp("rigid_body_repo"))


def _wheel_model_jobs(jobs, wheel, kind):
    """Jobs of rule ``kind`` (mobility or response, or a variant's study_mobility or
    study_response_{study}_{variant}) that evaluate the wheel models of ``wheel`` (a response
    job does so for every wheel it computes)."""
    return [j for j in jobs if (j.rule.endswith(kind) or j.rule.startswith(f"study_{kind}_"))
            and any(p.split("/")[-3] == wheel for p in j.output)]


@pytest.mark.workflow
def test_rigid_body_from_the_wheelset_mesh_is_an_input_of_the_wheels_models(fresh_repo):
    """The mobility and response jobs of a hub-clamped wheel (both evaluate its wheel models)
    read the wheelset's rigid_body.nc; the free wheelset's do not."""
    from workflow_helpers import dry_run

    target = [f"results/{w}/{kind}/350.nc" for w in ("straight_web", "wheelset")
              for kind in ("mobility", "response")]
    jobs = dry_run(fresh_repo, *target)
    [rigid] = [j for j in jobs if j.rule == "rigid_body"]
    assert rigid.wildcards["wheel"] == "wheelset" and rigid.input[0] == \
        "results/wheelset/mesh.nc"
    for kind in ("mobility", "response"):
        [wheel] = _wheel_model_jobs(jobs, "straight_web", kind)
        assert "results/wheelset/rigid_body.nc" in wheel.input, kind
    [free] = _wheel_model_jobs(jobs, "wheelset", "mobility")
    assert not any("rigid_body" in p for p in free.input)
    # a main-study response job serves every study wheel at its speed: with the free wheelset
    # alone it reads no rigid body
    (fresh_repo / "rb_wheelset.yaml").write_text(
        "study:\n  wheels: [wheelset]\n  speeds_kmh: [350]\n")
    jobs = dry_run(fresh_repo, "results/wheelset/response/350.nc", "--configfile",
                   "config/config.yaml", "rb_wheelset.yaml")
    [free] = _wheel_model_jobs(jobs, "wheelset", "response")
    assert free.output == ["results/wheelset/response/350.nc"]
    assert not any("rigid_body" in p for p in free.input)
    # explicit config values override the mesh: no rigid_body job, no such input
    (fresh_repo / "rb_override.yaml").write_text(
        "wheelset_rigid_body:\n  mass: 1300.0\n  roll_inertia: 500.0\n")
    jobs = dry_run(fresh_repo, *target, "--configfile", "config/config.yaml",
                   "rb_override.yaml")
    assert not [j for j in jobs if j.rule == "rigid_body"]
    for kind in ("mobility", "response"):
        [wheel] = _wheel_model_jobs(jobs, "straight_web", kind)
        assert not any("rigid_body" in p for p in wheel.input), kind


@pytest.mark.workflow
def test_rigid_body_study_variants(fresh_repo):
    """A variant of the wheelset profile gets its own rigid body, read by its hub-clamped
    wheels' response jobs; a variant that gives mass and roll inertia reads none; a variant of
    another wheel shares the main study's."""
    from workflow_helpers import dry_run

    studies = fresh_repo / "rb_studies"
    studies.mkdir(exist_ok=True)
    (studies / "axle.tsv").write_text(
        "variant\twheel.wheelset.dimensions.axle_body_radius\nthick\t0.095\n")
    (studies / "mass.tsv").write_text("variant\twheelset_rigid_body.mass\t"
                                      "wheelset_rigid_body.roll_inertia\nheavy\t1300\t500\n")
    (studies / "web.tsv").write_text(
        "variant\twheel.straight_web.dimensions.web_thickness\nthin\t0.022\n")
    (fresh_repo / "rb_studies.yaml").write_text("studies_dir: rb_studies\n")
    jobs = dry_run(fresh_repo, *[f"results/studies/{s}/{v}/straight_web/response/350.nc"
                                 for s, v in (("axle", "thick"), ("mass", "heavy"),
                                              ("web", "thin"))],
                   "--configfile", "config/config.yaml", "rb_studies.yaml")
    rigid = [j for j in jobs if j.rule in ("rigid_body", "study_rigid_body")]
    assert {(j.rule, j.output[0]) for j in rigid} == {
        ("study_rigid_body", "results/studies/axle/thick/wheelset/rigid_body.nc"),
        ("rigid_body", "results/wheelset/rigid_body.nc")}
    [thick] = [j for j in rigid if j.rule == "study_rigid_body"]
    assert thick.input[0] == "results/studies/axle/thick/wheelset/mesh.nc"
    by_variant = {j.output[0].split("/")[3]: j
                  for j in _wheel_model_jobs(jobs, "straight_web", "response")}
    assert "results/studies/axle/thick/wheelset/rigid_body.nc" in by_variant["thick"].input
    assert not any("rigid_body" in p for p in by_variant["heavy"].input)
    assert "results/wheelset/rigid_body.nc" in by_variant["thin"].input


def test_rigid_body_without_a_wheelset_profile_from_config_or_a_config_error():
    import copy

    import yaml

    from rollnoise.config import ConfigError, check_config, rigid_body_mesh_wheel, rigid_body_params

    config = yaml.safe_load(open("config/config.yaml"))
    assert rigid_body_mesh_wheel(config, "straight_web") == "wheelset"
    assert rigid_body_mesh_wheel(config, "wheelset") is None
    alone = copy.deepcopy(config)
    alone["study"]["wheels"] = ["straight_web"]
    check_config(alone)                     # without_wheelset gives the values
    assert rigid_body_mesh_wheel(alone, "straight_web") is None
    params = rigid_body_params(alone, "straight_web")
    fallback = config["wheelset_rigid_body"]["without_wheelset"]
    assert (params["mass"], params["roll_inertia"]) == (fallback["mass"],
                                                          fallback["roll_inertia"])
    terms = mobility.rigid_body_terms(params)
    assert terms["source"] == "config without_wheelset (the study has no wheelset profile)"
    assert rigid_body_params(config, "straight_web")["mass"] is None   # with a wheelset: mesh
    del alone["wheelset_rigid_body"]["without_wheelset"]
    with pytest.raises(ConfigError, match="wheelset_rigid_body.mass is null .* no profile of "
                       "kind wheelset"):
        check_config(alone)
    alone["wheelset_rigid_body"].update(mass=1300.0, roll_inertia=500.0)
    check_config(alone)
    assert rigid_body_mesh_wheel(alone, "straight_web") is None
    assert mobility.rigid_body_terms(rigid_body_params(alone, "straight_web"))["source"] == \
        "config"
