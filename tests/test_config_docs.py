"""The generated configuration reference and the documentation's links.

No Taichi here: the config models and the Markdown files only, so these run in a second.
"""
import re
import subprocess
import sys

import pytest
from terratire.engine import config, config_docs

MODELS = config_docs.walk()


def test_walk_finds_every_scenario_kind_and_nested_model():
    names = {m.__name__ for m in MODELS}
    assert {m.__name__ for m in config.SCENARIO_KINDS.values()} <= names
    assert {"Soil", "SoilLayer", "CompressionLaw", "TireSpec", "Elements", "Drivers", "Phase"} <= names


@pytest.mark.parametrize("model", MODELS, ids=lambda m: m.__name__)
def test_every_field_has_a_description(model):
    empty = [name for name, f in model.model_fields.items() if not (f.description or "").strip()]
    assert not empty, f"{model.__name__}: fields without a description: {empty}"


def test_every_field_is_in_the_page():
    text = config_docs.render()
    for model in MODELS:
        section = text.split(f"\n## {model.__name__}\n", 1)[1].split("\n## ", 1)[0]
        for name in model.model_fields:
            assert f"| `{name}` |" in section, f"{model.__name__}.{name} missing from its table"


def test_page_shows_ranges_choices_and_defaults():
    text = config_docs.render()
    assert "| `cells_per_column` | int | required | >= 1, <= 400 |" in text
    assert "one of `penalty`, `bekker`, `grahn`" in text
    assert "| `penalty_stiffness_pa_m` | float | `2e6` | > 0, <= 1e12 |" in text
    assert "exactly 7 items" in text


def test_check_passes_on_the_committed_file(repo):
    """What CI runs: the committed docs/configuration.md is what the generator writes."""
    res = subprocess.run([sys.executable, "-m", "terratire.engine.config_docs", "--check",
                          str(repo / "docs" / "configuration.md")], capture_output=True, text=True, cwd=repo,
                         check=False)
    assert res.returncode == 0, res.stderr


def test_check_fails_on_a_modified_copy(repo, tmp_path, capsys):
    copy = tmp_path / "configuration.md"
    text = (repo / "docs" / "configuration.md").read_text(encoding="utf-8")
    copy.write_text(text.replace("| `spacing_m` | float | required |", "| `spacing_m` | float | `0.02` |"),
                    encoding="utf-8")
    assert copy.read_text(encoding="utf-8") != text
    assert config_docs.main(["--check", str(copy)]) == 1
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and "out of date" in err and "config_docs" in err
    missing = tmp_path / "absent.md"
    assert config_docs.main(["--check", str(missing)]) == 1
    assert "missing" in capsys.readouterr().err
    assert config_docs.main([str(copy)]) == 0 and config_docs.main(["--check", str(copy)]) == 0


# --------------------------------------------------------------------------- links
LINK = re.compile(r"!?\[[^\]]*\]\(([^)\s]+)(?:\s+\"[^\"]*\")?\)")
FENCE = re.compile(r"```.*?```", re.DOTALL)
CODE = re.compile(r"```.*?```|`[^`\n]*`", re.DOTALL)


def _slug(heading: str) -> str:
    """GitHub's anchor for a Markdown heading."""
    text = re.sub(r"[`*]", "", heading.strip().lower())
    return re.sub(r"\s", "-", re.sub(r"[^\w\- ]", "", text))


def _doc_files(repo):
    return [repo / "README.md", repo / "CHANGELOG.md", *sorted((repo / "docs").glob("*.md"))]


def test_relative_links_in_readme_and_docs_resolve(repo):
    bad = []
    files = [f for f in _doc_files(repo) if f.is_file()]
    assert repo / "README.md" in files and len(files) > 3
    for md in files:
        body = CODE.sub("", md.read_text(encoding="utf-8"))
        for target in LINK.findall(body):
            if re.match(r"^[a-z][a-z0-9+.-]*:", target):       # http:, https:, mailto:
                continue
            path, _, anchor = target.partition("#")
            dest = (md.parent / path).resolve() if path else md
            if not dest.exists():
                bad.append(f"{md.name}: {target} (no such file)")
            elif anchor and dest.suffix == ".md":
                heads = {_slug(h) for h in re.findall(r"^#{1,6}\s+(.+)$", FENCE.sub("", dest.read_text(
                    encoding="utf-8")), re.MULTILINE)}
                if anchor not in heads:
                    bad.append(f"{md.name}: {target} (no heading #{anchor})")
    assert not bad, "broken links:\n" + "\n".join(bad)


def test_readme_links_every_doc(repo):
    readme = (repo / "README.md").read_text(encoding="utf-8")
    for doc in sorted((repo / "docs").glob("*.md")):
        assert f"docs/{doc.name}" in readme, f"README does not link docs/{doc.name}"
