"""The documentation stands on its own: every relative link and every repository path it cites
exists, and config/README.md describes exactly the keys of the config schema."""

from __future__ import annotations

import re
import subprocess
from pathlib import Path

import pytest
import yaml

from workflow_helpers import ROOT

#: Markdown files whose links and cited paths are checked
DOC_GLOBS = ("README.md", "docs/**/*.md", "config/**/*.md", "workflow/**/*.md")
#: a cited path must exist if it starts with one of these (results/ and logs/ are generated)
REPO_DIRS = ("src/", "tests/", "workflow/", "config/", "docs/", "benchmarks/", "profiles/")
REPO_FILES = {"README.md", "Makefile", "Snakefile", "pyproject.toml", "LICENSE",
              "CITATION.cff", ".snakemake-workflow-catalog.yml"}

LINK = re.compile(r"(?<!!)\[[^\]]*\]\(([^)\s]+)(?:\s+\"[^\"]*\")?\)|!\[[^\]]*\]\(([^)\s]+)\)")
CODE_SPAN = re.compile(r"(`+)(.+?)\1", re.DOTALL)
FENCE = re.compile(r"^```.*?^```", re.MULTILINE | re.DOTALL)
#: characters of placeholders and patterns: such a span is a template, not a path
TEMPLATE = re.compile(r"[{}*<>$|\[\]]")


def doc_files(root: Path = ROOT) -> list[Path]:
    files = {p for pattern in DOC_GLOBS for p in root.glob(pattern)}
    return sorted(p for p in files if not any(part.startswith(".") for part in
                                                p.relative_to(root).parts))


def broken_links(path: Path, root: Path = ROOT) -> list[str]:
    """Relative Markdown links of ``path`` whose target file does not exist."""
    text = FENCE.sub("", path.read_text())
    bad = []
    for match in LINK.finditer(text):
        target = match.group(1) or match.group(2)
        if re.match(r"^[a-z][a-z0-9+.-]*:", target) or target.startswith("#"):
            continue                                   # http:, mailto:, in-page anchors
        file = target.split("#", 1)[0]
        resolved = (root / file.lstrip("/")) if file.startswith("/") else path.parent / file
        if not resolved.exists():
            bad.append(f"{path.relative_to(root)}: link ({target}) -> no file {file}")
    return bad


def cited_paths(text: str) -> list[str]:
    """Repository paths cited in code spans (`src/rollnoise/x.py`, `pytest tests/t.py::f`)."""
    out = []
    for match in CODE_SPAN.finditer(text):
        for token in match.group(2).split():
            token = token.strip(".,;:()'\"")
            token = token.split("::", 1)[0]
            if not token or TEMPLATE.search(token) or "=" in token:
                continue
            if token.startswith(REPO_DIRS) or token in REPO_FILES:
                out.append(token)
    return out


def missing_citations(path: Path, root: Path = ROOT) -> list[str]:
    """Paths cited in code spans of ``path`` (relative to the repository root) that do not
    exist."""
    text = path.read_text()
    return [f"{path.relative_to(root)}: `{p}` does not exist" for p in cited_paths(text)
            if not (root / p).exists()]


TABLE_ROW = re.compile(r"^\|.*\|\s*$")
SEPARATOR = re.compile(r"^\|(\s*:?-+:?\s*\|)+\s*$")


def headless_tables(path: Path, root: Path = ROOT) -> list[str]:
    """Markdown tables of ``path`` whose second row is not the header separator (rows cut off
    from their header render as text)."""
    lines = FENCE.sub(lambda m: "\n" * m.group(0).count("\n"), path.read_text()).split("\n")
    bad = []
    for i, line in enumerate(lines):
        if not TABLE_ROW.match(line) or (i > 0 and TABLE_ROW.match(lines[i - 1])):
            continue                                   # not the first row of a table
        second = lines[i + 1] if i + 1 < len(lines) else ""
        if not SEPARATOR.match(second):
            bad.append(f"{path.relative_to(root)}:{i + 1}: table without a header row")
    return bad


def test_doc_files_found():
    names = {p.relative_to(ROOT).as_posix() for p in doc_files()}
    assert {"README.md", "docs/architecture.md", "docs/physics.md", "docs/bem.md",
            "docs/performance.md", "config/README.md"} <= names, names


@pytest.mark.parametrize("path", doc_files(), ids=lambda p: p.relative_to(ROOT).as_posix())
def test_links_and_cited_paths_exist(path):
    problems = broken_links(path) + missing_citations(path)
    assert not problems, "\n".join(problems)


@pytest.mark.parametrize("path", doc_files(), ids=lambda p: p.relative_to(ROOT).as_posix())
def test_tables_have_a_header_row(path):
    problems = headless_tables(path)
    assert not problems, "\n".join(problems)


def test_table_check_fails_on_rows_cut_off_from_their_header(tmp_path):
    page = tmp_path / "page.md"
    page.write_text("| a | b |\n|---|:-:|\n| 1 | 2 |\n\n## Section\ntext |v| x\n"
                    "| 3 | 4 |\n| 5 | 6 |\n```\n| in | fence |\n```\n")
    assert headless_tables(page, tmp_path) == ["page.md:7: table without a header row"]


def test_checks_fail_on_a_broken_link_and_a_missing_path(tmp_path):
    (tmp_path / "docs").mkdir()
    (tmp_path / "docs/there.md").write_text("x\n")
    page = tmp_path / "docs/page.md"
    page.write_text("[ok](there.md) [ok too](there.md#a) [web](https://example.org/x.md)\n"
                    "[broken](no_such_page.md) ![fig](img/none.png)\n"
                    "`docs/there.md` `docs/missing.md` `results/{wheel}/modes.nc`\n"
                    "```\n[in a fence](ignored.md)\n```\n")
    assert broken_links(page, tmp_path) == [
        "docs/page.md: link (no_such_page.md) -> no file no_such_page.md",
        "docs/page.md: link (img/none.png) -> no file img/none.png"]
    assert missing_citations(page, tmp_path) == ["docs/page.md: `docs/missing.md` does not exist"]


def test_code_cites_only_existing_docs():
    """Docstrings and comments that point to docs/*.md point to a file that exists."""
    files = subprocess.run(["git", "ls-files", "src", "tests", "workflow", "benchmarks",
                            "config", "Makefile", "Snakefile"], cwd=ROOT, capture_output=True,
                           text=True, check=True).stdout.split()
    problems = []
    for rel in files:
        path = ROOT / rel
        if path.suffix in {".py", ".smk", ".yaml", ".rst", ".tsv", ""} and path.is_file():
            for doc in set(re.findall(r"docs/[\w./-]*\w\.md", path.read_text(errors="replace"))):
                if not (ROOT / doc).is_file() and rel != "tests/test_docs.py":
                    problems.append(f"{rel}: cites {doc}, which does not exist")
    assert not problems, "\n".join(problems)


# --- config/README.md describes every key of the schema, and no other ----------------------

def schema_keys(schema: dict) -> set[str]:
    """Dotted paths of every property of the config schema (``$ref`` followed; items of a
    list of mappings as ``key[].item``)."""
    def resolve(node):
        ref = node.get("$ref")
        if isinstance(ref, str) and ref.startswith("#/"):
            target = schema
            for part in ref[2:].split("/"):
                target = target[part]
            return {**target, **{k: v for k, v in node.items() if k != "$ref"}}
        return node

    def walk(node, prefix):
        for name, sub in resolve(node).get("properties", {}).items():
            sub = resolve(sub)
            key = f"{prefix}.{name}" if prefix else name
            yield key
            yield from walk(sub, key)
            items = resolve(sub.get("items", {})) if isinstance(sub.get("items"), dict) else {}
            if "properties" in items:
                yield from walk(items, f"{key}[]")

    return set(walk(schema, ""))


def described_keys(text: str) -> set[str]:
    """Keys in the first column of the tables of config/README.md."""
    return set(re.findall(r"^\| `([^`]+)` \|", text, flags=re.MULTILINE))


def test_config_readme_describes_every_schema_key():
    schema = yaml.safe_load((ROOT / "workflow/schemas/config.schema.yaml").read_text())
    keys, described = schema_keys(schema), described_keys((ROOT / "config/README.md").read_text())
    assert keys - described == set(), f"schema keys not described in config/README.md: " \
                                      f"{sorted(keys - described)}"
    assert described - keys == set(), f"config/README.md describes keys the schema does " \
                                      f"not have: {sorted(described - keys)}"


def test_key_comparison_can_fail():
    schema = {"$defs": {"d": {"type": "object", "properties": {"x": {}}}},
              "properties": {"a": {"properties": {"b": {}}}, "c": {"$ref": "#/$defs/d"},
                             "l": {"type": "array", "items": {"properties": {"s": {}}}}}}
    assert schema_keys(schema) == {"a", "a.b", "c", "c.x", "l", "l[].s"}
    assert described_keys("| `a` | x |\n| `a.b` | y |\nnot `c` |\n") == {"a", "a.b"}


def test_citation_names_the_software_and_the_paper():
    cff = yaml.safe_load((ROOT / "CITATION.cff").read_text())
    assert cff["cff-version"] == "1.2.0" and cff["type"] == "software"
    assert cff["license"] == "MIT" and "MIT License" in (ROOT / "LICENSE").read_text()
    version = re.search(r'^version = "([^"]+)"', (ROOT / "pyproject.toml").read_text(),
                        re.MULTILINE).group(1)
    assert cff["version"] == version
    paper = cff["references"][0]
    assert paper["doi"] == "10.1016/j.jsv.2023.118180" and paper["doi"] in \
        (ROOT / "README.md").read_text()


def test_physics_doc_roughness_table_is_the_code_table():
    """docs/physics.md prints the ISO 3095:2013 limit; it must be the table the code uses."""
    from rollnoise import roughness

    text = (ROOT / "docs/physics.md").read_text()
    rows = re.findall(r"^\| (λ \(cm\)|L \(dB\)) \|(.+)\|$", text, flags=re.MULTILINE)
    cells = {"λ (cm)": [], "L (dB)": []}
    for name, row in rows:
        cells[name] += [float(c.replace("−", "-")) for c in row.split("|")]
    assert cells["λ (cm)"] == list(roughness.ISO3095_2013_WAVELENGTH_CM)
    assert cells["L (dB)"] == list(roughness.ISO3095_2013_LEVEL_DB)


def test_bem_doc_sphere_table_is_the_exact_solution():
    """The sphere efficiencies printed in docs/bem.md are σ_l = 1/((ka)²|h_l′(ka)|²) to the
    digits shown."""
    from radiation_reference import sigma_sphere

    text = (ROOT / "docs/bem.md").read_text()
    header = re.search(r"^\| \(l, m\) \| ka = (.+)\|$", text, flags=re.MULTILINE)
    ka = [float(c.replace("ka =", "")) for c in header.group(1).split("|")]
    rows = re.findall(r"^\| \((\d), \d\)(?:, \(\d, \d\))? \|(.+)\|$", text, flags=re.MULTILINE)
    assert [int(l) for l, _ in rows] == [0, 1, 2, 3]
    for l, row in rows:
        for x, cell in zip(ka, row.split("|"), strict=True):
            digits = len(cell.strip().split("e")[0].replace(".", "").lstrip("0"))
            exact = sigma_sphere(int(l), x)
            assert float(cell) == pytest.approx(exact, rel=10.0 ** (1 - digits)), (l, x, cell)
