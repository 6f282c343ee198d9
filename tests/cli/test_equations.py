"""``rollerracer equations``: the printed equations are the ones the package computes with."""

from __future__ import annotations

import json
import re
import shutil
import subprocess
import sys

import numpy as np
import pytest
from cli_helpers import assert_one_line_error, run

from rollerracer import ReducedParams
from rollerracer.model import Model
from rollerracer.symbolic import printing


@pytest.mark.parametrize(
    ("form", "markers"),
    [
        ("text", ["v1' = (A - C) v1 - B + D", "S1 = c1*cos(phi) + c2", "Lambda_12 =", "phi''"]),
        ("latex", [r"\begin{align*}", r"\Lambda_2^{(0)}", r"\ddot\varphi", r"\end{align*}",
                   r"N_{1} &="]),
        ("python", ["dv1 = (A - C)*v1 - B + D", "lambda2 = Lambda2_2*v1**2"]),
        ("sympy", ["from sympy import cos, sin, symbols", 'k1, k2 = symbols("k1 k2", '
                   "nonnegative=True)", "dv1 = (A - C)*v1 - B + D"]),
    ],
)
def test_each_form_prints(capsys, form, markers):
    code, out, err = run(capsys, "equations", "--form", form)
    assert code == 0 and err == ""
    for marker in markers:
        assert marker in out
    assert out == printing.load_forms()[form]


def test_default_form_is_text(capsys):
    assert run(capsys, "equations")[1] == printing.load_forms()["text"]


def _evaluate_python_form(params: ReducedParams, phi, dphi, ddphi, v1):
    namespace = {"sin": np.sin, "cos": np.cos, "phi": phi, "dphi": dphi, "ddphi": ddphi, "v1": v1}
    namespace.update(params.as_dict())
    exec(printing.load_forms()["python"], namespace)  # noqa: S102 - our own committed data
    return namespace["dv1"], namespace["lambda1"], namespace["lambda2"]


@pytest.mark.parametrize("seed", [0, 1, 2, 3])
def test_python_form_is_the_model(seed):
    rng = np.random.default_rng(seed)
    params = ReducedParams(
        J1=rng.uniform(1, 30), J2=rng.uniform(-5, 5), M=rng.uniform(1, 5),
        c1=rng.uniform(0.5, 3), c2=rng.uniform(0.5, 3), delta=rng.uniform(-5, 10),
        eps=rng.uniform(-3, 3), k1=rng.uniform(0, 1), k2=rng.uniform(0, 1),
        b1=rng.uniform(0, 2), b2=rng.uniform(0, 2),
    )  # fmt: skip
    n = 200
    phi = rng.uniform(-1.0, 1.0, n)  # |phi| < 1 keeps S1 = c1 cos(phi) + c2 > 0
    dphi, ddphi, v1 = rng.normal(size=(3, n)) * [[2.0], [3.0], [5.0]]
    dv1, lambda1, lambda2 = _evaluate_python_form(params, phi, dphi, ddphi, v1)
    model = Model(params)
    expected = model.multipliers(phi, dphi, ddphi, v1)
    np.testing.assert_allclose(dv1, model.dv1(phi, dphi, ddphi, v1), rtol=1e-10, atol=1e-10)
    np.testing.assert_allclose(lambda1, expected[0], rtol=1e-10, atol=1e-10)
    np.testing.assert_allclose(lambda2, expected[1], rtol=1e-10, atol=1e-10)


def test_python_form_differs_from_a_wrong_model():
    # the comparison above has teeth: another parameter set gives other numbers
    params = ReducedParams(J1=30, J2=3, M=3, c1=2, c2=1, delta=2, eps=1, k1=0.1, b1=1)
    phi, dphi, ddphi, v1 = np.array([0.3]), np.array([0.5]), np.array([-0.2]), np.array([1.5])
    dv1, lambda1, _ = _evaluate_python_form(params.replace(J2=3.1), phi, dphi, ddphi, v1)
    model = Model(params)
    assert abs(dv1 - model.dv1(phi, dphi, ddphi, v1))[0] > 1e-6
    assert abs(lambda1 - model.multipliers(phi, dphi, ddphi, v1)[0])[0] > 1e-6


def test_bad_form_is_a_one_line_error(capsys):
    code, out, err = run(capsys, "equations", "--form", "pdf")
    assert code == 2 and out == ""
    lines = err.splitlines()
    assert len(lines) == 1 and lines[0].startswith("rollerracer: error: ")
    assert "'pdf'" in lines[0] and "latex, python, sympy, text" in lines[0]


def test_cli_call_does_not_import_sympy():
    code = (
        "import sys, io, contextlib; from rollerracer.cli import main\n"
        "with contextlib.redirect_stdout(io.StringIO()): main(['equations', '--form', 'latex'])\n"
        "print('sympy' in sys.modules)"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "False"


def test_data_file_is_package_data():
    data = json.loads(printing.data_path().read_text(encoding="utf-8"))
    assert set(data["forms"]) == set(printing.FORMS)


def test_readable_removes_trigonometric_identities():
    import sympy as sp

    from rollerracer.symbolic.symbols import J1, M, c1, c2, phi

    s, c = sp.sin(phi), sp.cos(phi)
    zero = s**6 + c**6 - 3 * c**4 + 3 * c**2 - 1
    assert printing.readable(zero * J1 / (c1 * c + c2)) == 0
    den = J1 * s**2 + M * (c1 * c + c2) ** 2
    G, S1 = sp.symbols("G S1", real=True)
    assert printing.readable(s / (den * (c1 * c + c2) ** 2)) == s / (G * S1**2)


@pytest.mark.slow
def test_stored_forms_are_up_to_date():
    from rollerracer.symbolic.codegen import reduced_equations

    equations = reduced_equations()  # shared with tests/symbolic/test_codegen.py
    assert printing.data_path().read_text(encoding="utf-8") == printing.equations_json(equations)


@pytest.mark.skipif(shutil.which("pdflatex") is None,
                    reason="no pdflatex (.ci/run installs Debian's texlive-latex-base)")
def test_standalone_document_compiles_and_every_line_fits_the_page(capsys, tmp_path):
    """A real LaTeX run of ``--standalone --out``: no error, no overfull line."""
    code, out, err = run(capsys, "equations", "--standalone", "--out", tmp_path / "eq.tex")
    assert code == 0 and err == "" and out == f"wrote {tmp_path / 'eq.tex'}\n"
    document = (tmp_path / "eq.tex").read_text(encoding="utf-8")
    assert document == printing.latex_document()
    assert printing.load_forms()["latex"] in document
    result = subprocess.run(
        ["pdflatex", "-interaction=nonstopmode", "-halt-on-error", "eq.tex"],
        cwd=tmp_path, capture_output=True, text=True, timeout=300,
    )  # fmt: skip
    log = (tmp_path / "eq.log").read_text(encoding="latin-1")
    assert result.returncode == 0, log[-3000:]
    assert "Overfull \\hbox" not in log, re.findall(r"Overfull \\hbox.*", log)
    assert (tmp_path / "eq.pdf").stat().st_size > 1000


def test_standalone_is_a_whole_document(capsys):
    code, out, err = run(capsys, "equations", "--standalone")
    assert code == 0 and err == ""
    assert out.startswith("\\documentclass{article}\n\\usepackage{amsmath}\n")
    assert out.rstrip().endswith("\\end{document}")
    assert out.count(r"\begin{align*}") == out.count(r"\end{align*}") == 1


def test_standalone_needs_the_latex_form(capsys):
    code, out, err = run(capsys, "equations", "--standalone", "--form", "text")
    assert_one_line_error(code, err, "--standalone", "--form latex", "text")
    assert out == ""


@pytest.mark.parametrize("form", printing.FORMS)
def test_out_writes_the_form_to_a_file(capsys, tmp_path, form):
    target = tmp_path / f"equations.{form}"
    code, out, err = run(capsys, "equations", "--form", form, "--out", target)
    assert code == 0 and err == "" and out == f"wrote {target}\n"
    assert target.read_text(encoding="utf-8") == printing.load_forms()[form]
    assert [p.name for p in tmp_path.iterdir()] == [target.name]  # no temporary left behind


def test_out_into_a_missing_folder_is_a_one_line_error(capsys, tmp_path):
    code, _, err = run(capsys, "equations", "--out", tmp_path / "no" / "eq.tex")
    assert_one_line_error(code, err, "does not exist")


#: the longest line of each printed form (LaTeX by the page-width layout, the others by the
#: wrapping of the code forms); no form has a line over printing.MAX_LINE_CHARS = 200
LINE_LIMITS = {"latex": printing.MAX_LINE_CHARS, "python": printing.CODE_LINE_CHARS,
               "sympy": printing.CODE_LINE_CHARS, "text": printing.CODE_LINE_CHARS}


@pytest.mark.parametrize("form", printing.FORMS)
def test_no_printed_line_is_too_long(form):
    assert set(LINE_LIMITS) == set(printing.FORMS) and printing.MAX_LINE_CHARS == 200
    lines = printing.load_forms()[form].splitlines()
    longest = max(lines, key=len)
    assert len(longest) <= LINE_LIMITS[form] <= printing.MAX_LINE_CHARS, longest
    if form == "latex":
        assert max(len(line) for line in printing.latex_document().splitlines()) <= 200


def test_wrap_sum_breaks_outer_sums_first_and_keeps_the_text():
    text = "a*(b + c + d) + e*(f - g) - h"
    lines = printing.wrap_sum(text, 0, 2, width=14)
    assert lines == ["a*(b + c + d)", "  + e*(f - g)", "  - h"]
    assert " ".join(line.strip() for line in lines) == text
    # no sum outside parentheses: broken inside them
    inner = printing.wrap_sum("x*(aaaa + bbbb + cccc)", 0, 2, width=12)
    assert inner == ["x*(aaaa", "  + bbbb", "  + cccc)"]
    # a piece still too long is broken inside, one step (4) further in
    nested = printing.wrap_sum("aa + b*(cccc + dddd)", 0, 2, width=12)
    assert nested == ["aa", "  + b*(cccc", "      + dddd)"]
    assert printing.wrap_sum("short", 0, 2, width=10) == ["short"]


def _sympy_namespace() -> dict:
    namespace: dict = {}
    exec(printing.load_forms()["sympy"], namespace)  # noqa: S102 - our own committed data
    return namespace


def test_sympy_form_read_back_by_parse_expr_and_by_python_agree():
    """Two readings of the sympy form: parse_expr (sympy_expressions) and running it."""
    expressions = printing.sympy_expressions()
    namespace = _sympy_namespace()
    assert set(expressions) == {"S1", "G", "A", "B", "C", "D", "dv1", "lambda1", "lambda2"} | {
        f"Lambda{i}_{p}" for i in (1, 2) for p in (2, 1, 0)}
    for name, expression in expressions.items():
        assert namespace[name] == expression, name  # structurally equal, same symbols


def test_sympy_expressions_are_in_the_packages_symbols():
    from rollerracer.symbolic import symbols

    allowed = {symbols.phi, symbols.dphi, symbols.ddphi, symbols.v1, *symbols.REDUCED}
    expressions = printing.sympy_expressions()
    for name, expression in expressions.items():
        assert expression.free_symbols <= allowed, (name, expression.free_symbols - allowed)
    assert symbols.k1 in expressions["C"].free_symbols  # k1 nonnegative, as derived
    assert expressions["S1"] == symbols.c1 * sympy_cos(symbols.phi) + symbols.c2


def sympy_cos(x):
    import sympy as sp

    return sp.cos(x)


@pytest.mark.parametrize("seed", [0, 1])
def test_sympy_expressions_are_the_model(seed):
    """The SymPy expressions evaluate to the generated numpy model (an independent route:
    codegen's cse-and-NumPyPrinter code of the same derivation)."""
    import sympy as sp

    from rollerracer.symbolic import symbols

    rng = np.random.default_rng(seed)
    params = ReducedParams(
        J1=rng.uniform(1, 30), J2=rng.uniform(-5, 5), M=rng.uniform(1, 5),
        c1=rng.uniform(0.5, 3), c2=rng.uniform(0.5, 3), delta=rng.uniform(-5, 10),
        eps=rng.uniform(-3, 3), k1=rng.uniform(0, 1), k2=rng.uniform(0, 1),
        b1=rng.uniform(0, 2), b2=rng.uniform(0, 2),
    )  # fmt: skip
    phi, dphi, ddphi, v1 = rng.uniform(-1, 1, 20), *rng.normal(size=(3, 20))
    arguments = (symbols.phi, symbols.dphi, symbols.ddphi, symbols.v1, *symbols.REDUCED)
    values = [params.as_dict()[s.name] for s in symbols.REDUCED]
    expressions = printing.sympy_expressions()
    model = Model(params)
    expected = {"dv1": model.dv1(phi, dphi, ddphi, v1)}
    expected["lambda1"], expected["lambda2"] = model.multipliers(phi, dphi, ddphi, v1)
    for name, reference in expected.items():
        f = sp.lambdify(arguments, expressions[name], "numpy")
        np.testing.assert_allclose(f(phi, dphi, ddphi, v1, *values), reference,
                                   rtol=1e-10, atol=1e-10)  # fmt: skip


@pytest.mark.slow
def test_sympy_form_round_trip_is_the_derivation():
    """parse_expr of the printed sympy form gives the derived expressions: equal to 45 of 60
    significant digits at seeded random rational points of all 15 symbols (two different
    rational functions of these symbols and cos, sin phi agree so closely at a random point
    only by accident; sp.simplify of the difference, exact, ran for hours on 2 cores)."""
    import mpmath
    import sympy as sp

    from rollerracer.symbolic.codegen import reduced_equations
    from rollerracer.symbolic.symbols import ddphi, dphi, v1

    equations = reduced_equations()  # shared with tests/symbolic/test_codegen.py
    expressions = printing.sympy_expressions()
    rng = np.random.default_rng(2018)
    for name in ("dv1", "lambda1", "lambda2"):
        # the derivation's v1', lambda_i: {(i, j, k): coefficient of v1^i phi'^j phi''^k}
        derived = sum(coefficient * v1**i * dphi**j * ddphi**k
                      for (i, j, k), coefficient in getattr(equations, name).items())
        symbols = sorted(expressions[name].free_symbols | derived.free_symbols, key=str)
        printed_f = sp.lambdify(symbols, expressions[name], "mpmath")
        derived_f = sp.lambdify(symbols, derived, "mpmath")
        with mpmath.workdps(60):
            for _ in range(4):
                point = [mpmath.mpf(int(n)) / 97 for n in rng.integers(20, 200, len(symbols))]
                a, b = printed_f(*point), derived_f(*point)
                assert abs(a - b) <= mpmath.mpf(10) ** -45 * max(abs(a), abs(b), 1), name


def test_every_definition_is_used_and_every_name_defined():
    text = printing.load_forms()["latex"]
    defined = re.findall(r"^(S_1|S_2|G|N_\{\d+\}) &=", text, flags=re.M)
    assert "S_1" in defined and "G" in defined and len(defined) == len(set(defined))
    body = "\n".join(line for line in text.splitlines() if not line.startswith("%"))
    for name in defined:
        uses = len(re.findall(rf"(?<![\\\w]){re.escape(name)}(?!\w)", body))
        assert uses >= 2, f"{name} is defined but not used"
    numbers = sorted(int(k) for k in re.findall(r"N_\{(\d+)\}", body))
    assert set(numbers) == set(range(1, max(numbers) + 1))  # N_1 ... N_k, none missing
    for form in printing.FORMS:  # S2 occurs in none of the coefficients
        assert "S2" not in printing.load_forms()[form] and "S_2" not in printing.load_forms()[form]


def test_the_width_estimate_orders_strings_by_printed_width():
    narrow = printing.latex_glyphs(r"c_{1} \cos\varphi")
    wide = printing.latex_glyphs(r"J_{1} M c_{1}^{2} \cos^{2}\varphi + 2 J_1 \delta")
    assert 0 < narrow < wide
