"""Sphinx configuration of the rollerracer documentation site.

Why these tools:

* **Sphinx** -- the generator of the scientific Python documentation a reader knows (SciPy,
  NumPy, PyDy, python-control): autodoc reads the API reference from the docstrings, with
  cross-references between the pages checked by the build (``nitpicky``).
* **MyST** (through ``myst_nb``, which contains MyST-parser) -- the Markdown pages of ``docs/``
  stay plain Markdown, readable on the repository, and become site pages unchanged; ``myst_nb``
  also renders (and executes) the tutorial notebook.
* **autodoc + autosummary + napoleon** -- one page per public name, generated from the
  ``__all__`` of the package and of each subpackage (``_templates/autosummary/module.rst``);
  napoleon reads the project's docstring style, **numpydoc**; type hints are shown in the
  descriptions.
* **sphinx-gallery** -- the scripts of ``examples/`` are run at build time and their figures
  drawn into the gallery, so an example that breaks breaks the build.
* **furo** -- a maintained theme from PyPI with a search box, a light/dark mode and no assets
  fetched from elsewhere.
* **sphinx-mathjax-offline** -- MathJax served from the site itself: the build and the site
  fetch nothing (no CDN, no intersphinx inventories).

Build: ``python -m sphinx -W --keep-going -b html docs docs/_build/html`` (the README's line;
``.ci/docs`` runs it in CI).
"""

from __future__ import annotations

import importlib
import inspect
import re
import sys
from pathlib import Path

from sphinx.ext.napoleon.docstring import NumpyDocstring
from sphinx.pycode import ModuleAnalyzer
from sphinx.util.docstrings import prepare_docstring

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parent / "src"))

import rollerracer  # noqa: E402

#: the modules of the API reference (docs/api.md lists the same, in this order): the package,
#: its public modules errors and units, and every subpackage with an ``__all__``
API_MODULES = [
    "rollerracer", "rollerracer.errors", "rollerracer.units", "rollerracer.controls",
    "rollerracer.engines", "rollerracer.model", "rollerracer.analysis", "rollerracer.studies",
    "rollerracer.plotting", "rollerracer.paper", "rollerracer.explorer", "rollerracer.numerics",
    "rollerracer.export", "rollerracer.cli",
]

project = "rollerracer"
author = "rollerracer developers"
copyright = "the rollerracer developers (MIT licence)"
version = release = rollerracer.__version__

extensions = [
    "myst_nb",
    "sphinx.ext.autodoc",
    "sphinx.ext.autosummary",
    "sphinx.ext.napoleon",
    "sphinx.ext.mathjax",
    "sphinx-mathjax-offline",
    "sphinx_gallery.gen_gallery",
]

source_suffix = {".rst": "restructuredtext", ".md": "myst-nb", ".ipynb": "myst-nb"}
exclude_patterns = [
    "_build",
    "**.ipynb_checkpoints",
    # sphinx-gallery writes a notebook of every example next to its page: a download, not a page
    "auto_examples/*.ipynb",
    "auto_examples/*.py",
]
templates_path = ["_templates"]

# -- HTML -------------------------------------------------------------------------------------
html_theme = "furo"
html_title = f"rollerracer {release}"
html_static_path: list[str] = []
html_show_sourcelink = False

# -- MyST and notebooks -----------------------------------------------------------------------
myst_enable_extensions = ["dollarmath", "amsmath", "colon_fence"]
myst_heading_anchors = 3
# the tutorial is stored without outputs and executed at every build (CI also runs it by nbmake)
nb_execution_mode = "force"
nb_execution_timeout = 300
nb_execution_raise_on_error = True
nb_execution_show_tb = True
nb_merge_streams = True

# -- API reference ----------------------------------------------------------------------------
autosummary_generate = True
autosummary_imported_members = True  # the package's names are re-exported from its modules
autosummary_ignore_module_all = False  # ... and __all__ says which of them are public
autodoc_typehints = "description"
autodoc_typehints_format = "short"
autodoc_member_order = "bysource"
autodoc_default_options = {"show-inheritance": True}
autodoc_preserve_defaults = True
napoleon_google_docstring = False
napoleon_numpy_docstring = True
napoleon_use_rtype = False
# an Attributes section as a field list (the members autodoc documents are not repeated)
napoleon_use_ivar = True


def _public(module_name: str) -> dict[str, object]:
    """The public names of a module: its ``__all__`` (or, without one, what it defines)."""
    module = importlib.import_module(module_name)
    names = getattr(module, "__all__", None)
    if names is None:
        names = [n for n, v in vars(module).items()
                 if not n.startswith("_") and getattr(v, "__module__", None) == module_name]
    return {name: getattr(module, name) for name in names}


def _documented_elsewhere() -> list[str]:
    """Names of the package root that a subpackage's page documents already (the same
    object): the root page links to that page instead of documenting the object twice."""
    others = {id(obj) for name in API_MODULES[1:] for obj in _public(name).values()}
    return [name for name, obj in _public("rollerracer").items() if id(obj) in others]


def _constants(module_name: str) -> list[str]:
    """The public names of a module that are data (autosummary lists only the attributes a
    module defines with a doc comment, not the constants it re-exports)."""
    return [name for name, obj in _public(module_name).items()
            if not name.startswith("_") and not (inspect.isclass(obj) or callable(obj)
                                                 or inspect.ismodule(obj))]


autosummary_context = {
    "elsewhere": {"rollerracer": _documented_elsewhere()},
    "constants": {name: _constants(name) for name in API_MODULES},
}

# -- cross-references: every one must resolve ------------------------------------------------
nitpicky = True
# words of numpydoc type descriptions that are not objects
nitpick_ignore = [
    ("py:class", word)
    for word in ("optional", "array_like", "array-like", "callable", "default", "sequence")
]

# -- gallery ----------------------------------------------------------------------------------
sphinx_gallery_conf = {
    "examples_dirs": str(HERE.parent / "examples"),
    "gallery_dirs": "auto_examples",
    "filename_pattern": r"/plot_",
    "within_subsection_order": "FileNameSortKey",
    "abort_on_example_error": True,
    "download_all_examples": False,
    "remove_config_comments": True,
    "matplotlib_animations": False,
    "image_scrapers": ("matplotlib",),
    "write_computation_times": False,
    "show_memory": False,
}


#: the abbreviations of the type hints of the package (``np.ndarray``; ``Axes`` and ``Figure``
#: are imported under TYPE_CHECKING only, so autodoc sees them as written)
ALIASES = {"np": "numpy", "xr": "xarray", "pd": "pandas", "sp": "sympy", "pn": "panel",
           "Axes": "matplotlib.axes.Axes", "Figure": "matplotlib.figure.Figure"}


def _resolve(target: str):
    """The object a dotted name imports to, or None."""
    head, dot, rest = target.partition(".")
    if head in ALIASES:
        target = ALIASES[head] + dot + rest
    parts = target.split(".")
    for cut in range(len(parts), 0, -1):
        try:
            obj = importlib.import_module(".".join(parts[:cut]))
        except Exception:  # noqa: BLE001 -- not a module: try a shorter prefix
            continue
        try:
            for attr in parts[cut:]:
                obj = getattr(obj, attr)
        except AttributeError:
            return None
        return obj
    return None


_documented: dict[int, str] = {}


def _documented_names(env) -> dict[int, str]:
    """id(object) -> the name under which the API reference documents it (computed once)."""
    if not _documented:
        for name in sorted(env.get_domain("py").objects, key=len):
            obj = _resolve(name)
            if inspect.isclass(obj) or inspect.isroutine(obj) or inspect.ismodule(obj):
                _documented.setdefault(id(obj), name)
    return _documented


def _missing_reference(app, env, node, contnode):
    """Link a re-exported name to its documented page; keep code names the reference omits.

    ``rollerracer.trajectory.Trajectory`` (how a type hint names it) is the object documented
    as ``rollerracer.Trajectory``: the link goes there. A name that imports (an internal module
    of the package, a numpy or standard-library type) but has no page is shown as code without
    a link; a name that imports to nothing stays a warning, so a broken reference fails the
    build.
    """
    if node.get("refdomain") != "py":
        return None
    target = node.get("reftarget", "")
    module = node.get("py:module")
    candidates = [target] + ([f"{module}.{target}"] if module else [])
    candidates += [f"rollerracer.{target}"]
    if "." not in target:  # a bare name of a type hint: where the package's modules define it
        candidates += sorted(f"{name}.{target}" for name, mod in list(sys.modules.items())
                             if name.startswith("rollerracer") and target in vars(mod)
                             and getattr(vars(mod)[target], "__module__", None) == name)
    for candidate in candidates:
        obj = _resolve(candidate)
        if obj is None:
            continue
        name = _documented_names(env).get(id(obj))
        if name is not None:
            from sphinx.util.nodes import make_refnode

            entry = env.get_domain("py").objects[name]
            return make_refnode(app.builder, node["refdoc"], entry.docname, entry.node_id,
                                contnode, name)
        return contnode
    return None


# Docstrings still written as plain text that the build cannot parse as reStructuredText and
# that live in modules another branch is rewriting now: shown verbatim, as written, until they
# are converted to numpydoc (docs/contributing.md). Remove a name once its docstring parses.
VERBATIM = {
    "rollerracer.scenario.Scenario",
    "rollerracer.scenario.Provenance",
}

_ROLE = re.compile(r":(func|meth|class|data|attr|mod|obj|exc):`(~?)([A-Za-z_][\w.]*)`")


def _qualify_references(app, what, name, obj, options, lines):
    """Read a reference of a docstring in the docstring's own module, as Python does.

    ``:data:`MAX_HARMONICS``` in a method of ``rollerracer.model.model.Model`` means
    ``rollerracer.model.model.MAX_HARMONICS``; the page that shows the docstring may be that
    of ``rollerracer.model``, where the short name means nothing. A name that resolves in the
    docstring's module (or its class) is written out in full; the others are left alone.
    """
    obj = getattr(obj, "fget", None) or getattr(obj, "func", None) or obj  # a property
    module = getattr(obj, "__module__", None) or ""
    owner = getattr(obj, "__qualname__", "").rpartition(".")[0]
    if not module.startswith("rollerracer"):
        return
    scopes = [f"{module}.{owner}"] if owner else []
    if inspect.isclass(obj):
        scopes.insert(0, f"{module}.{obj.__qualname__}")
    scopes += [module, module.rpartition(".")[0]]

    def qualify(match: re.Match) -> str:
        role, tilde, target = match.groups()
        if target.startswith("rollerracer"):
            return match.group(0)
        for scope in scopes:
            if scope and _resolve(f"{scope}.{target}") is not None:
                title = target.rpartition(".")[2] if tilde else target
                return f":{role}:`{title} <{scope}.{target}>`"
        return match.group(0)

    lines[:] = [_ROLE.sub(qualify, line) for line in lines]


def _verbatim(app, what, name, obj, options, lines):
    """Show the docstrings of VERBATIM as written (a literal block)."""
    real = f"{getattr(obj, '__module__', '')}.{getattr(obj, '__qualname__', '')}"
    if real in VERBATIM and lines:
        lines[:] = ["::", ""] + ["   " + line for line in lines] + [""]


def _data_docstring(app, what, name, obj, options, lines):
    """A re-exported constant has the doc comment (``#:``) of the module that defines it, not
    the docstring of its type (``dict``'s, which autodoc would show otherwise)."""
    if what != "data":
        return
    short = name.rpartition(".")[2]
    for module_name, module in sorted(sys.modules.items()):
        if module_name.startswith("rollerracer") and vars(module).get(short) is obj:
            try:
                docs = ModuleAnalyzer.for_module(module_name).find_attr_docs()
            except Exception:  # noqa: BLE001 -- no source to analyse
                continue
            if ("", short) in docs:
                lines[:] = list(docs[("", short)])
                return
    type_doc = prepare_docstring(type(obj).__doc__ or "")
    if [line.strip() for line in lines if line.strip()] == [
            line.strip() for line in type_doc if line.strip()]:
        lines[:] = []


def _no_inline_attribute_type(self):
    """numpydoc gives the type of an attribute in the class's Attributes section or by its
    annotation, not as "type: text" on its first line: napoleon would otherwise read the words
    before the first colon of a property's docstring as a type."""
    first = self._lines.next()
    rest = self._dedent(self._consume_to_end())
    return "", self.__class__([first, *rest], self._config).lines()


NumpyDocstring._consume_inline_attribute = _no_inline_attribute_type


def setup(app):
    app.connect("missing-reference", _missing_reference)
    # before napoleon's own handler (priority 500): these read the docstring as written
    app.connect("autodoc-process-docstring", _data_docstring, priority=390)
    app.connect("autodoc-process-docstring", _verbatim, priority=400)
    app.connect("autodoc-process-docstring", _qualify_references, priority=450)
