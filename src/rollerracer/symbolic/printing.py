"""Readable printed forms of the derived equations, stored as data for ``rollerracer equations``.

The derivation takes minutes, so the CLI never runs it: ``python -m
rollerracer.symbolic.codegen`` writes ``rollerracer/data/equations.json`` together with the
numeric module, and :func:`load_forms` only reads that file (this module imports SymPy inside
the functions that build the forms, not at import).  A slow test regenerates the file and
checks it is unchanged; a fast one evaluates the ``python`` form and compares it with
:class:`~rollerracer.model.Model`, so the printout is the package's equation.

What is printed, in the paper's reduced parameters: the reduced equation (2.6)
v1' = (A - C) v1 - B + D with A, B, C, D as functions of phi, phi', phi'', and the multipliers
in the structure (2.5) lambda_i = Lambda_i2 v1^2 + Lambda_i1 v1 + Lambda_i0, where Lambda_i2
depends on phi, Lambda_i1 on (phi, phi') and Lambda_i0 on (phi, phi', phi'').

How the coefficients are made readable: sin(phi) = s and cos(phi) = c are treated as
independent symbols and every numerator and denominator is reduced modulo s^2 + c^2 - 1
(which removes identities such as sin^6 + cos^6 - 3 cos^4 + 3 cos^2 - 1 = 0 that trigsimp
leaves), the result is factored, and each factor is recognised as one of the abbreviations

    S1 = c1 cos(phi) + c2,   S2 = c1 + c2 cos(phi),   G = J1 sin(phi)^2 + M S1^2

(S1, S2 are the paper's; G is the denominator J1 sin^2 + M S1^2 of (2.6)) or else written
in whichever of cos(phi), S1 or S2 gives the shortest expression.  Every rewritten
coefficient is checked numerically against the derived one before it is printed.  Only the
abbreviations that occur are defined.

The latex form fits a page: a numerator wider than LATEX_INLINE_GLYPHS (or a product of
narrower sums wider than LATEX_PRODUCT_GLYPHS) is named N_k and written out after its
equation, every row and every N_k broken at its top-level sums into lines of at most
LATEX_LINE_GLYPHS (a test compiles :func:`latex_document` with pdflatex and checks that no line
is overfull).  The python, sympy and text forms are broken before + and - into lines of at
most CODE_LINE_CHARS (:func:`wrap_sum`); no line of any form exceeds MAX_LINE_CHARS.

The sympy form is Python code defining the equations as SymPy expressions in the package's
symbols; :func:`sympy_expressions` reads it back with ``sympy.parse_expr`` into
``{name: expression}`` for a Python user (a slow test checks they equal the derivation).
"""

from __future__ import annotations

import json
import math
import random
import re
from importlib import resources
from pathlib import Path
from typing import TYPE_CHECKING, Any

from ..errors import InvalidParameterError
from .structure import DV1_FACTORS, PAPER_TERMS

if TYPE_CHECKING:  # pragma: no cover
    import sympy as sp

    from .reduction import ReducedEquations

__all__ = [
    "FORMS",
    "load_forms",
    "printed_form",
    "sympy_expressions",
    "latex_document",
    "wrap_sum",
    "build_forms",
    "equations_json",
    "data_path",
    "write_equations_data",
]

#: the printed forms, in the order ``--form`` lists them
FORMS: tuple[str, ...] = ("latex", "python", "sympy", "text")
#: the longest line of the python, sympy and text forms (the latex form is laid out by
#: LATEX_LINE_GLYPHS); a test checks every form against MAX_LINE_CHARS
CODE_LINE_CHARS = 100
#: no line of any printed form is longer than this
MAX_LINE_CHARS = 200
DATA_NAME = "equations.json"

# --- reading the stored forms (no SymPy) ---------------------------------------------------


def load_forms() -> dict[str, str]:
    """The stored printed forms ``{form: text}`` from ``rollerracer/data/equations.json``."""
    text = resources.files("rollerracer").joinpath("data", DATA_NAME).read_text(encoding="utf-8")
    return dict(json.loads(text)["forms"])


def printed_form(form: str) -> str:
    """One stored printed form.

    Raises:
        InvalidParameterError: ``form`` is not one of :data:`FORMS` (the message lists them).
    """
    if form not in FORMS:
        raise InvalidParameterError(f"unknown form {form!r}; known forms: {', '.join(FORMS)}")
    return load_forms()[form]


def latex_document() -> str:
    """The latex form as a complete document (article, amsmath, \\allowdisplaybreaks) that
    pdflatex compiles: what ``rollerracer equations --standalone`` writes."""
    return (
        "\\documentclass{article}\n"
        "\\usepackage{amsmath}\n"
        "\\allowdisplaybreaks\n"
        "\\begin{document}\n"
        "\\section*{The derived equations of the Roller Racer}\n"
        "The reduced equation (2.6) and the multipliers (2.5) in the paper's reduced\n"
        "parameters, as derived by rollerracer.\n"
        + printed_form("latex")
        + "\\end{document}\n"
    )


def sympy_expressions() -> dict[str, sp.Expr]:
    """The derived equations as SymPy expressions, for a Python user: ``{name: expression}``.

    The names are those of ``rollerracer equations --form sympy``: the abbreviations S1 and G,
    A, B, C, D and ``dv1`` = v1' of (2.6), ``Lambda{i}_{p}`` and ``lambda1``, ``lambda2`` of
    (2.5).  Every expression is written out in the symbols of
    :mod:`rollerracer.symbolic.symbols` (phi, dphi, ddphi, v1 and the reduced parameters, with
    their assumptions), S1 and G substituted, so ``sympy_expressions()["dv1"]`` is v1' itself.
    Read from the stored sympy form with ``sympy.parse_expr`` (no derivation runs).
    """
    import ast

    from sympy.parsing.sympy_parser import parse_expr

    from .symbols import REDUCED, ddphi, dphi, phi, v1

    text = printed_form("sympy")
    namespace: dict[str, Any] = {s.name: s for s in (phi, dphi, ddphi, v1, *REDUCED)}
    expressions: dict[str, sp.Expr] = {}
    for node in ast.parse(text).body:
        if not (isinstance(node, ast.Assign) and isinstance(node.targets[0], ast.Name)):
            continue  # the import and the symbol declarations (the namespace has them)
        source = " ".join(ast.get_source_segment(text, node.value).split())  # one line
        expression = parse_expr(source, local_dict=dict(namespace))
        namespace[node.targets[0].id] = expressions[node.targets[0].id] = expression
    return expressions


def data_path() -> Path:
    """Where the committed data file lives in the source tree."""
    return Path(__file__).resolve().parent.parent / "data" / DATA_NAME


# --- building the forms (SymPy) --------------------------------------------------------------


def _abbreviations():
    import sympy as sp

    from .symbols import J1, M, c1, c2, phi

    S1, S2, G = sp.symbols("S1 S2 G", real=True)
    s, c = sp.symbols("s_ c_", real=True)  # sin(phi), cos(phi) as independent symbols
    definitions = {
        S1: c1 * sp.cos(phi) + c2,
        S2: c1 + c2 * sp.cos(phi),
    }
    definitions[G] = J1 * sp.sin(phi) ** 2 + M * S1**2
    in_sc = {
        S1: c1 * c + c2,
        S2: c1 + c2 * c,
        G: J1 * (1 - c**2) + M * (c1 * c + c2) ** 2,
    }
    return (S1, S2, G), (s, c), definitions, in_sc


def _readable_factor(f: sp.Expr, s, c, names, in_sc) -> sp.Expr:
    """One polynomial factor in (s, c): an abbreviation, or its shortest rewriting."""
    import sympy as sp

    from .symbols import c1, c2, phi

    S1, S2, G = names
    if f == s:
        return sp.sin(phi)
    for name in (S1, S2, G):
        ratio = sp.cancel(f / in_sc[name])
        if not ratio.has(s, c):
            return ratio * name
    trig = {s: sp.sin(phi), c: sp.cos(phi)}
    if f.has(s):
        return sp.expand(f).subs(trig)

    def by_powers(g: sp.Expr, variable: sp.Symbol) -> sp.Expr:
        poly = sp.Poly(sp.expand(g), variable)
        return sp.Add(*(sp.factor(coef) * variable**k for (k,), coef in poly.terms()))

    candidates = [by_powers(f, c).subs(trig)]
    for name, cos_in_name in ((S1, (S1 - c2) / c1), (S2, (S2 - c1) / c2)):
        rewritten = by_powers(f.subs(c, cos_in_name), name)
        # only if it stays a polynomial with polynomial coefficients (no 1/c1 or 1/c2)
        if not rewritten.has(c) and sp.fraction(sp.together(rewritten))[1] == 1:
            candidates.append(rewritten)
    return min(candidates, key=sp.count_ops)


def _readable_polynomial(p: sp.Expr, s, c, names, in_sc) -> sp.Expr:
    import sympy as sp

    constant, factors = sp.factor_list(p, s, c)
    result = sp.nsimplify(constant)
    for f, multiplicity in factors:
        result = result * _readable_factor(f, s, c, names, in_sc) ** multiplicity
    return result


def readable(expr: sp.Expr) -> sp.Expr:
    """``expr`` (in phi and the reduced parameters) in terms of sin, cos, S1, S2 and G."""
    import sympy as sp

    from .symbols import phi

    names, (s, c), _, in_sc = _abbreviations()
    relation = s**2 + c**2 - 1
    in_trig = sp.together(expr.subs({sp.sin(phi): s, sp.cos(phi): c}))
    if in_trig.has(phi):
        raise ValueError(f"unexpected function of phi in {expr}")
    numerator, denominator = sp.fraction(in_trig)
    numerator = sp.rem(sp.expand(numerator), relation, s)
    denominator = sp.rem(sp.expand(denominator), relation, s)
    if numerator == 0:
        return sp.Integer(0)
    quotient = sp.cancel(numerator / denominator)
    numerator, denominator = sp.fraction(quotient)
    numerator = sp.rem(sp.expand(numerator), relation, s)
    denominator = sp.rem(sp.expand(denominator), relation, s)
    return _readable_polynomial(numerator, s, c, names, in_sc) / _readable_polynomial(
        denominator, s, c, names, in_sc
    )


def _check_same(original: sp.Expr, rewritten: sp.Expr, definitions, trials: int = 5) -> None:
    """Numerical check that the rewriting did not change the function."""
    import sympy as sp

    from .symbols import REDUCED, phi

    S1, S2, G = definitions
    expanded = rewritten.subs(G, definitions[G]).subs({S1: definitions[S1], S2: definitions[S2]})
    rng = random.Random(20180983)
    for _ in range(trials):
        values = {symbol: rng.uniform(0.5, 2.0) for symbol in REDUCED}
        values[phi] = rng.uniform(-3.0, 3.0)
        a = complex(sp.N(original.subs(values), 30))
        b = complex(sp.N(expanded.subs(values), 30))
        if not math.isclose(a.real, b.real, rel_tol=1e-12, abs_tol=1e-12 * (1 + abs(a))):
            raise AssertionError(f"rewriting changed {original}: {a} != {b}")


def readable_equations(equations: ReducedEquations) -> dict[str, Any]:
    """The pieces to print: A, B, C, D and the Lambda coefficients, each made readable.

    Returns ``{"A": {(j, k): expr}, ..., "Lambda1": {i: {(j, k): expr}}, ...}`` where each
    dict maps the exponents of (phi', phi'') to a phi-dependent coefficient.
    """
    import sympy as sp

    _, _, definitions, _ = _abbreviations()

    def nice(expr):
        rewritten = readable(expr)
        _check_same(expr, rewritten, definitions)
        return rewritten

    dv1 = equations.dv1
    pieces: dict[str, Any] = {"A": {}, "B": {}, "C": {}, "D": {}}
    for factor, (monomial, sign) in DV1_FACTORS.items():
        paper, exponents = PAPER_TERMS[factor]
        pieces[paper][exponents] = nice(sign * dv1.get(monomial, sp.Integer(0)))
    known = {monomial for monomial, _ in DV1_FACTORS.values()}
    if set(dv1) - known:
        raise ValueError(f"v1' has unexpected terms {sorted(set(dv1) - known)}")
    for name in ("lambda1", "lambda2"):
        structure = getattr(equations, name)
        by_power: dict[int, dict[tuple[int, int], sp.Expr]] = {2: {}, 1: {}, 0: {}}
        for (i, j, k), coefficient in sorted(structure.items(), reverse=True):
            by_power[i][(j, k)] = nice(coefficient)
        pieces[name.replace("lambda", "Lambda")] = by_power
    return pieces


class _Printer:
    """How one form prints symbols, expressions and assignments."""

    def __init__(self, form: str):
        import sympy as sp

        from .symbols import J1, J2, M, b1, b2, c1, c2, ddphi, delta, dphi, eps, k1, k2, phi

        self.form = form
        S1, S2, G = sp.symbols("S1 S2 G", real=True)
        if form == "latex":
            names = {
                phi: r"\varphi", dphi: r"\dot\varphi", ddphi: r"\ddot\varphi",
                delta: r"\delta", eps: r"\varepsilon", J1: "J_1", J2: "J_2", M: "M",
                c1: "c_1", c2: "c_2", b1: "b_1", b2: "b_2", k1: "k_1", k2: "k_2",
                S1: "S_1", S2: "S_2", G: "G",
            }  # fmt: skip
            self._print = lambda e: sp.latex(e, symbol_names=names)
        elif form == "text":
            rename = {dphi: sp.Symbol("phi'"), ddphi: sp.Symbol("phi''")}
            self._print = lambda e: sp.sstr(e.subs(rename)).replace("**", "^")
        else:
            self._print = lambda e: sp.sstr(e)
        self._monomial_symbols = (dphi, ddphi)

    def expr(self, e) -> str:
        return self._print(e)

    def term(self, powers: tuple[int, int], coefficient) -> str:
        """coefficient * phi'^j * phi''^k, the coefficient bracketed if it is a sum."""
        import sympy as sp

        j, k = powers
        monomial = self._monomial_symbols[0] ** j * self._monomial_symbols[1] ** k
        body = self.expr(coefficient)
        if monomial == 1:
            return body
        if isinstance(coefficient, sp.Add):
            body = rf"\left({body}\right)" if self.form == "latex" else f"({body})"
        times = " " if self.form == "latex" else " * " if self.form == "text" else "*"
        return f"{self.expr(monomial)}{times}{body}"

    def sum(self, terms: dict[tuple[int, int], Any]) -> str:
        parts = [self.term(p, c) for p, c in terms.items() if c != 0]
        return " + ".join(parts) if parts else "0"


def build_forms(equations: ReducedEquations) -> dict[str, str]:
    """The printed forms ``{"latex": ..., "python": ..., "text": ...}`` of the equations."""
    pieces = readable_equations(equations)
    return {form: _render(form, pieces) for form in FORMS}


def _render(form: str, pieces: dict[str, Any]) -> str:
    printer = _Printer(form)
    (S1, S2, G), _, definitions, _ = _abbreviations()
    used = _used_abbreviations(pieces, (S1, S2, G), definitions)
    abbreviations = [
        (symbol, printer.expr(symbol), printer.expr(definitions[symbol]))
        for symbol in (S1, S2, G)
        if symbol in used
    ]
    rows: list[tuple[str, str]] = [(name, value) for _, name, value in abbreviations]
    rows += [(name, printer.sum(pieces[name])) for name in ("A", "B", "C", "D")]
    lambda_rows = []
    for i in (1, 2):
        for power in (2, 1, 0):
            lambda_rows.append(
                (f"Lambda{i}_{power}", printer.sum(pieces[f"Lambda{i}"][power]), i, power)
            )
    if form in ("python", "sympy"):
        lines = _sympy_header() if form == "sympy" else [
            "# The derived equations of the Roller Racer (rollerracer equations --form python).",
            "# Inputs: phi, dphi, ddphi (phi', phi''), v1 and the reduced parameters",
            "# J1, J2, M, c1, c2, delta, eps, k1, k2, b1, b2; sin and cos from math or numpy.",
        ]
        code_rows = [*rows, ("dv1", "(A - C)*v1 - B + D  # (2.6)")]
        code_rows += [(name, value) for name, value, _, _ in lambda_rows]
        code_rows += [(f"lambda{i}", f"Lambda{i}_2*v1**2 + Lambda{i}_1*v1 + Lambda{i}_0  # (2.5)")
                      for i in (1, 2)]  # fmt: skip
        for name, value in code_rows:
            lines += _assignment(name, value)
        return "\n".join(lines) + "\n"
    if form == "text":
        lines = [
            "Reduced equation (2.6), derived, in the paper's reduced parameters:",
            "  v1' = (A - C) v1 - B + D",
            "where",
        ]
        lines += _text_rows([(name, value) for name, value in rows])
        lines += [
            "",
            "Multipliers (2.5): lambda_i = Lambda_i2 v1^2 + Lambda_i1 v1 + Lambda_i0, i = 1, 2",
            "(lambda1 is the lateral force on wheel pair 1 along n1; the force on pair 2 is",
            "-lambda2 n2), where",
        ]
        lines += _text_rows([(f"Lambda_{i}{power}", value) for _, value, i, power in lambda_rows])
        return "\n".join(lines) + "\n"
    # latex
    layout = _LatexLayout(printer)
    lines = [
        "% The derived equations of the Roller Racer (rollerracer equations --form latex).",
        "% Needs amsmath. Long numerators are named N_k and written out after the equation",
        "% that uses them; \\allowdisplaybreaks in the preamble lets the block run over pages.",
        r"\begin{align*}",
    ]
    body: list[str] = [r"\dot v_1 &= (A - C)\, v_1 - B + D"]
    written = 0

    def emit(name: str, parts: list[str]) -> None:
        nonlocal written
        body.append(f"{name} &= {parts[0]}")
        body.extend(rf"&\quad {part}" for part in parts[1:])
        while written < len(layout.definitions):
            symbol, definition = layout.definitions[written]
            written += 1
            body.append(f"{symbol} &= {definition[0]}")
            body.extend(rf"&\quad {part}" for part in definition[1:])

    for symbol in (S1, S2, G):
        if symbol in used:
            emit(layout.latex(symbol), [layout.latex(definitions[symbol])])
    for name in ("A", "B", "C", "D"):
        emit(name, layout.rows(pieces[name]))
    body.append(r"\lambda_i &= \Lambda_i^{(2)} v_1^2 + \Lambda_i^{(1)} v_1 + \Lambda_i^{(0)},"
                r" \quad i = 1, 2")
    for i in (1, 2):
        for power in (2, 1, 0):
            emit(rf"\Lambda_{i}^{{({power})}}", layout.rows(pieces[f"Lambda{i}"][power]))
    lines.append(" \\\\\n".join(body))
    lines.append(r"\end{align*}")
    return "\n".join(lines) + "\n"


def _sympy_header() -> list[str]:
    """The opening of the sympy form: what it is and the package's symbols, declared."""
    from .symbols import REDUCED, ddphi, dphi, phi, v1

    lines = [
        "# The derived equations of the Roller Racer as SymPy expressions",
        "# (rollerracer equations --form sympy). Run it as Python to define S1, G, A, B, C, D,",
        "# dv1, Lambda1_2, ..., lambda2 (each right-hand side is also read by sympy.parse_expr);",
        "# rollerracer.symbolic.printing.sympy_expressions() returns them as a dict. The symbols",
        "# are those of rollerracer.symbolic.symbols, with the same assumptions.",
        "from sympy import cos, sin, symbols",
    ]
    for family in ((phi, dphi, ddphi, v1), REDUCED):
        groups: dict[str, list[str]] = {}
        for symbol in family:
            groups.setdefault(_assumption(symbol), []).append(symbol.name)
        for assumption, names in groups.items():
            lines.append(f'{", ".join(names)} = symbols("{" ".join(names)}", {assumption}=True)')
    return lines


def _assumption(symbol) -> str:
    """The one assumption the package's symbol was declared with (checked to rebuild it)."""
    import sympy as sp

    for assumption in ("positive", "nonnegative", "real"):
        if getattr(symbol, f"is_{assumption}") and sp.Symbol(symbol.name, **{assumption: True}) \
                == symbol:
            return assumption
    raise ValueError(f"symbol {symbol!r} has assumptions the sympy form cannot declare")


def _assignment(name: str, value: str) -> list[str]:
    """``name = value`` as Python lines of at most CODE_LINE_CHARS (parenthesised if broken)."""
    code, _, comment = value.partition("  # ")
    tail = f"  # {comment}" if comment else ""
    if len(name) + 3 + len(value) <= CODE_LINE_CHARS:
        return [f"{name} = {value}"]
    lines = wrap_sum(code, 4, 4)
    return [f"{name} = (", " " * 4 + lines[0], *lines[1:], f"){tail}"]


def _text_rows(rows: list[tuple[str, str]]) -> list[str]:
    """The ``  name = value`` rows of the text form, broken into lines of CODE_LINE_CHARS."""
    lines = []
    for name, value in rows:
        prefix = f"  {name} = "
        broken = wrap_sum(value, len(prefix), 6)
        lines += [prefix + broken[0], *broken[1:]]
    return lines


def wrap_sum(text: str, first: int, indent: int, width: int = CODE_LINE_CHARS) -> list[str]:
    """``text`` (a printed expression) broken before binary ``+``/``-`` into lines of at most
    ``width`` characters; the first line is to follow ``first`` characters, the others are
    indented by ``indent`` spaces (and included in the returned strings).

    The outermost sums are broken first; a piece still too long is broken inside its
    parentheses, one indentation step (4) further in.  The breaks are inside parentheses or
    the caller's own brackets, so a Python expression stays valid.
    """
    return [(" " * col if k else "") + line
            for k, (col, line) in enumerate(_wrap(text, first, indent, width))]  # fmt: skip


def _wrap(text: str, first: int, indent: int, width: int) -> list[tuple[int, str]]:
    if first + len(text) <= width:
        return [(first, text)]
    depth, cuts = 0, {}
    for i, char in enumerate(text):
        if char in "([{":
            depth += 1
        elif char in ")]}":
            depth -= 1
        elif char in "+-" and text[i - 1 : i] == " " and text[i + 1 : i + 2] == " ":
            cuts.setdefault(depth, []).append(i)
    if not cuts:
        return [(first, text)]  # nothing to break at (a test checks the result's width)
    bounds = [0, *cuts[min(cuts)], len(text)]
    pieces = [text[a:b].strip() for a, b in zip(bounds, bounds[1:], strict=False)]
    lines: list[tuple[int, str]] = []
    column, current = first, pieces[0]
    for piece in pieces[1:]:
        if column + len(current) + 1 + len(piece) <= width:
            current = f"{current} {piece}"
        else:
            lines.append((column, current))
            column, current = indent, piece
    lines.append((column, current))
    out: list[tuple[int, str]] = []
    for column, line in lines:
        out += _wrap(line, column, column + 4, width)
    return out


def _used_abbreviations(pieces: dict[str, Any], symbols, definitions) -> set:
    """The abbreviations that occur in the printed coefficients (or in a used definition)."""
    expressions = []
    for name in ("A", "B", "C", "D"):
        expressions += list(pieces[name].values())
    for i in (1, 2):
        for power in (2, 1, 0):
            expressions += list(pieces[f"Lambda{i}"][power].values())
    used = {symbol for symbol in symbols if any(e.has(symbol) for e in expressions)}
    for symbol in list(used):
        used |= {other for other in symbols if definitions[symbol].has(other)}
    return used


# --- LaTeX layout: lines that fit a page -----------------------------------------------------

#: widest printed line, in estimated glyphs, right of the alignment point (a 10 pt article
#: text width holds about 60; the test compiles the output and checks for overfull lines)
LATEX_LINE_GLYPHS = 50
#: a factor wider than this (glyphs) in a numerator gets a name N_k, written out below
LATEX_INLINE_GLYPHS = 34
#: a product of such narrower factors wider than this gets its widest sum named too (it would
#: otherwise make one line of a fraction and its monomial wider than a line)
LATEX_PRODUCT_GLYPHS = 44


def _tidy_latex(text: str) -> str:
    """Shorter trigonometric notation: \\cos{\\left(\\varphi \\right)} -> \\cos\\varphi."""
    return re.sub(r"\\(sin|cos)(\^\{\d+\})?\{\\left\(\\varphi \\right\)\}", r"\\\1\2\\varphi",
                  text)


def latex_glyphs(text: str) -> int:
    """A rough width of a LaTeX math string in glyphs (commands, braces and scripts
    discounted; binary + and - counted with their spaces)."""
    s = re.sub(r"\\(left|right)\b", "", text)
    s = re.sub(r"\\(sin|cos)\b", "xxx", s)
    s = re.sub(r"\\(quad)\b", "xx", s)
    s = re.sub(r"\\[a-zA-Z]+", "x", s)
    s = re.sub(r"[{}^_\s&\\,]", "", s)
    return len(s) + 2 * (s.count("+") + s.count("-"))


class _LatexLayout:
    """Prints coefficients for the latex form: wide sums inside them become named numerators
    N_1, N_2, ... (collected in :attr:`definitions`), each written out broken at its
    top-level sums."""

    def __init__(self, printer: _Printer):
        self.printer = printer
        self.definitions: list[tuple[str, list[str]]] = []

    def latex(self, expr) -> str:
        return _tidy_latex(self.printer.expr(expr))

    def _name(self, expr) -> str:
        """A new name N_k for the sum ``expr``, its lines recorded in :attr:`definitions`."""
        name = f"N_{{{len(self.definitions) + 1}}}"
        index = len(self.definitions)
        self.definitions.append((name, []))  # reserve k before inner sums take k + 1, ...
        self.definitions[index] = (name, self.broken(expr))
        return name

    def short(self, expr, budget: int) -> str:
        """``expr`` printed, its wide sum factors replaced by named numerators."""
        import sympy as sp

        text = self.latex(expr)
        if latex_glyphs(text) <= budget:
            return text
        if isinstance(expr, sp.Add):
            return self._name(expr)
        if isinstance(expr, sp.Pow) and isinstance(expr.base, sp.Add):
            return rf"{self._name(expr.base)}^{{{self.latex(expr.exp)}}}"
        if isinstance(expr, sp.Mul):
            coefficient, factors = expr.as_coeff_mul()
            sign = "- " if coefficient < 0 else ""
            number = abs(coefficient)
            lead = sign + ("" if number == 1 else self.latex(number) + " ")
            sums = [isinstance(f, sp.Add) or (isinstance(f, sp.Pow) and isinstance(f.base, sp.Add))
                    for f in factors]  # fmt: skip
            parts = []
            for factor, is_sum in zip(factors, sums, strict=True):
                if is_sum and latex_glyphs(self.latex(factor)) > LATEX_INLINE_GLYPHS:
                    parts.append(self.short(factor, 0))
                    sums[len(parts) - 1] = False  # named already
                elif isinstance(factor, sp.Add):
                    parts.append(rf"\left({self.latex(factor)}\right)")
                else:
                    parts.append(self.latex(factor))
            # a product of sums each narrow enough may still be too wide for a line: name the
            # widest remaining sum until the product fits
            width = max(budget, LATEX_PRODUCT_GLYPHS)
            while latex_glyphs(lead + " ".join(parts)) > width and any(sums):
                widest = max((i for i, is_sum in enumerate(sums) if is_sum),
                             key=lambda i: latex_glyphs(parts[i]))  # fmt: skip
                parts[widest] = self.short(factors[widest], 0)
                sums[widest] = False
            return lead + " ".join(parts)
        return text

    def broken(self, expr) -> list[str]:
        """The lines of a sum: its top-level terms joined up to LATEX_LINE_GLYPHS wide."""
        import sympy as sp

        terms = expr.as_ordered_terms() if isinstance(expr, sp.Add) else [expr]
        return _summed_lines([self.short(term, LATEX_LINE_GLYPHS - 4) for term in terms])

    def coefficient(self, coefficient) -> str:
        """One phi-dependent coefficient as a fraction with short numerator and denominator."""
        import sympy as sp

        numerator, denominator = sp.fraction(sp.together(coefficient))
        top = self.short(numerator, LATEX_INLINE_GLYPHS)
        if denominator == 1:
            return top
        return rf"\frac{{{top}}}{{{self.latex(denominator)}}}"

    def term(self, powers: tuple[int, int], coefficient) -> str:
        j, k = powers
        monomial = self.printer._monomial_symbols[0] ** j * self.printer._monomial_symbols[1] ** k
        body = self.coefficient(coefficient)
        return body if monomial == 1 else f"{self.latex(monomial)}\\, {body}"

    def rows(self, terms: dict) -> list[str]:
        """The lines of a row: its terms joined, broken at its top-level sum when too wide."""
        return _summed_lines([self.term(p, c) for p, c in terms.items() if c != 0] or ["0"])


def _summed_lines(terms: list[str]) -> list[str]:
    """The printed terms of a sum joined by + or - into lines of at most LATEX_LINE_GLYPHS."""
    lines: list[str] = []
    current = ""
    for i, term in enumerate(terms):
        text = term
        if i:
            text = f"- {term[1:].lstrip()}" if term.startswith("-") else f"+ {term}"
        if current and latex_glyphs(current + text) > LATEX_LINE_GLYPHS:
            lines.append(current)
            current = text
        else:
            current = f"{current} {text}".strip()
    lines.append(current)
    return lines


def equations_json(equations: ReducedEquations) -> str:
    """The full text of ``data/equations.json``."""
    return forms_json(build_forms(equations))


def forms_json(forms: dict[str, str]) -> str:
    """The text of ``data/equations.json`` holding the printed ``forms``."""
    data = {
        "generator": "python -m rollerracer.symbolic.codegen (rollerracer.symbolic.printing)",
        "description": "printed forms of the derived reduced equation (2.6) and multipliers "
        "(2.5) in the paper's reduced parameters",
        "forms": forms,
    }
    return json.dumps(data, indent=2, ensure_ascii=False) + "\n"


def write_equations_data(equations: ReducedEquations, path: Path | None = None) -> Path:
    """Write :func:`equations_json` to ``path`` (default :func:`data_path`), atomically."""
    path = data_path() if path is None else Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_suffix(".tmp")
    tmp.write_text(equations_json(equations), encoding="utf-8")
    tmp.replace(path)
    return path
