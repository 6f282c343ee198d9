"""The committed generated module is exactly what the derivation produces today."""

from __future__ import annotations

import pytest

from rollerracer.symbolic import codegen


@pytest.mark.slow
def test_generated_module_is_up_to_date():
    assert codegen.generated_path().read_text() == codegen.generate_source()


def test_generated_module_is_not_imported_with_sympy():
    import subprocess
    import sys

    code = "import sys, rollerracer, rollerracer.model; print('sympy' in sys.modules)"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "False"
