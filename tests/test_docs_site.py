"""The documentation site's sources, checked without building it: every page of docs/ is in a
toctree, CITATION.cff and CHANGELOG.md name the version of _version.py, the API reference lists
every module whose __all__ it promises, and each gallery example is a titled plot_ script."""

from __future__ import annotations

import ast
import re
import tomllib
from pathlib import Path

import pytest
import yaml

import rollerracer
from rollerracer._version import __version__

ROOT = Path(__file__).resolve().parents[1]
DOCS = ROOT / "docs"


def _toctree_entries() -> set[str]:
    """Every entry of every {toctree} block of the Markdown pages of docs/."""
    entries = set()
    for page in DOCS.glob("*.md"):
        for block in re.findall(r"```\{toctree\}\n(.*?)```", page.read_text(encoding="utf-8"),
                                re.S):
            entries |= {line.strip() for line in block.splitlines()
                        if line.strip() and not line.startswith(":")}
    return entries


def test_every_page_is_in_a_toctree():
    entries = _toctree_entries()
    pages = {p.stem for p in DOCS.glob("*.md") if p.stem != "index"}
    pages |= {p.stem for p in DOCS.glob("*.ipynb")}
    missing = pages - entries
    assert not missing, f"pages no toctree of docs/index.md lists: {sorted(missing)}"
    # and every entry is a page (or the generated gallery)
    assert entries - pages <= {"auto_examples/index"}


def test_citation_parses_and_names_the_version():
    cff = yaml.safe_load((ROOT / "CITATION.cff").read_text(encoding="utf-8"))
    assert cff["cff-version"].startswith("1.2")
    assert str(cff["version"]) == __version__
    paper = cff["preferred-citation"]
    assert paper["doi"] == "10.1134/S1560354718070134"
    assert [a["family-names"] for a in paper["authors"]] == ["Bizyaev", "Borisov", "Mamaev"]
    assert paper["journal"] == "Regular and Chaotic Dynamics" and paper["volume"] == 23


def test_changelog_has_an_entry_for_the_version():
    text = (ROOT / "CHANGELOG.md").read_text(encoding="utf-8")
    headings = re.findall(r"^## \[?([0-9][^\s\]]*)", text, re.M)
    assert headings and headings[0] == __version__, headings


def test_the_version_is_written_once():
    meta = tomllib.loads((ROOT / "pyproject.toml").read_text(encoding="utf-8"))
    assert "version" not in meta["project"] and "version" in meta["project"]["dynamic"]
    attr = meta["tool"]["setuptools"]["dynamic"]["version"]["attr"]
    assert attr == "rollerracer._version.__version__"
    assert rollerracer.__version__ == __version__


def _conf_api_modules() -> list[str]:
    tree = ast.parse((DOCS / "conf.py").read_text(encoding="utf-8"))
    for node in tree.body:
        if isinstance(node, ast.Assign) and getattr(node.targets[0], "id", "") == "API_MODULES":
            return ast.literal_eval(node.value)
    raise AssertionError("docs/conf.py has no API_MODULES")


def test_the_api_reference_lists_every_subpackage_with_an_all():
    listed = re.findall(r"^   (rollerracer[\w.]*)$", (DOCS / "api.md").read_text(encoding="utf-8"),
                        re.M)
    assert listed == _conf_api_modules()
    import importlib
    import pkgutil
    for info in pkgutil.iter_modules(rollerracer.__path__):
        if not info.ispkg:
            continue
        module = importlib.import_module(f"rollerracer.{info.name}")
        if hasattr(module, "__all__"):
            assert module.__name__ in listed, f"{module.__name__} has __all__ but no API page"


@pytest.mark.parametrize("script", sorted((ROOT / "examples").glob("*.py")), ids=lambda p: p.name)
def test_gallery_examples_are_titled_plot_scripts(script):
    assert script.name.startswith("plot_")
    doc = ast.get_docstring(ast.parse(script.read_text(encoding="utf-8")))
    assert doc is not None
    title, underline = doc.splitlines()[:2]
    assert set(underline) == {"="} and len(underline) >= len(title), script.name


def test_at_least_ten_examples_and_a_tutorial():
    assert len(list((ROOT / "examples").glob("plot_*.py"))) >= 10
    assert (DOCS / "tutorial.ipynb").is_file()


def test_api_pages_name_every_public_name():
    """After a build (skipped without one): every name of each __all__ has its page or its
    entry in the generated API reference."""
    generated = DOCS / "generated"
    if not generated.is_dir():
        pytest.skip("the site is not built (python -m sphinx ... docs docs/_build/html)")
    import importlib
    for module_name in _conf_api_modules():
        module = importlib.import_module(module_name)
        page = (generated / f"{module_name}.rst").read_text(encoding="utf-8")
        for name in getattr(module, "__all__", ()):
            if name.startswith("_") or isinstance(getattr(module, name), type(rollerracer)):
                continue  # the version string; submodules have their own pages
            assert re.search(rf"^   {re.escape(name)}$", page, re.M), (module_name, name)
