"""Configuration files, --set items and atomic writes."""

from __future__ import annotations

import os
import stat

import pytest

from rollerracer import ConfigError, OutputError, RollerRacerError
from rollerracer.io import atomic_open, atomic_write, check_writable, load_config, parse_set

GOOD = """
t_end = 12.5
[params]
J1 = 30
M = 3
[control]
kind = "harmonic"
alpha = 0.5
[initial]
v1_0 = 0.25
"""


def _write(tmp_path, text, name="c.toml"):
    path = tmp_path / name
    path.write_text(text, encoding="utf-8")
    return path


def test_load_config(tmp_path):
    config = load_config(_write(tmp_path, GOOD))
    assert config == {
        "t_end": 12.5,
        "params": {"J1": 30, "M": 3},
        "control": {"kind": "harmonic", "alpha": 0.5},
        "initial": {"v1_0": 0.25},
    }


def test_malformed_toml_names_the_file_and_tomllib_message(tmp_path):
    path = _write(tmp_path, "[params]\nJ1 = = 3\n", name="broken.toml")
    with pytest.raises(ConfigError) as info:
        load_config(path)
    message = str(info.value)
    assert "broken.toml" in message and "malformed TOML" in message
    assert "line 2" in message  # tomllib's own message locates the error


@pytest.mark.parametrize(
    ("text", "bad", "allowed"),
    [
        ("[parameters]\nJ1 = 1\n", "'parameters'", "params, physical, control, initial"),
        ("tend = 3\n", "'tend'", "t_end"),
        ("[params]\nJ3 = 1\n", "'J3'", "J1, J2, M, c1, c2, delta, eps, k1, k2, b1, b2"),
        ("[initial]\nv2_0 = 0\n", "'v2_0'", "v1_0, psi_0, x_0, y_0"),
        ("[control]\nalpha = 1\nomega = 1\n", "'omega'", "kind, alpha, Omega, beta"),
        ('[control]\nkind = "fourier"\nbeta = 1\n', "'beta'", "kind, Omega, a0, cos, sin"),
        ('[control]\nkind = "square"\n', "'square'", "harmonic, fourier"),
    ],
)
def test_unknown_keys_are_errors_listing_the_allowed_ones(tmp_path, text, bad, allowed):
    with pytest.raises(ConfigError) as info:
        load_config(_write(tmp_path, text))
    assert bad in str(info.value) and allowed in str(info.value)
    assert isinstance(info.value, RollerRacerError)


def test_sections_must_be_tables(tmp_path):
    with pytest.raises(ConfigError, match=r"\[params\] must be a table, got 3"):
        load_config(_write(tmp_path, "params = 3\n"))


def test_missing_config_file(tmp_path):
    with pytest.raises(ConfigError, match="cannot read config file .*nothere.toml"):
        load_config(tmp_path / "nothere.toml")


def test_parse_set():
    assert parse_set(["alpha=1.5", " M = 3", "alpha=2", "t_end=1e3"]) == {
        "alpha": 2.0,
        "M": 3.0,
        "t_end": 1000.0,
    }
    assert parse_set([]) == {}


@pytest.mark.parametrize(
    ("item", "quoted"),
    [("alpha", "'alpha'"), ("=3", "'=3'"), ("alpha=abc", "'abc'"), ("alpha=", "'alpha='")],
)
def test_parse_set_errors_quote_the_item(item, quoted):
    with pytest.raises(ConfigError) as info:
        parse_set([item])
    assert quoted in str(info.value)


def test_atomic_write_success_and_mode(tmp_path):
    target = tmp_path / "out.txt"
    atomic_write(target, lambda p: p.write_text("hello"))
    assert target.read_text() == "hello"
    assert os.listdir(tmp_path) == ["out.txt"]
    mask = os.umask(0)
    os.umask(mask)
    assert stat.S_IMODE(target.stat().st_mode) == 0o666 & ~mask


def test_atomic_write_failure_leaves_nothing_behind(tmp_path):
    target = tmp_path / "out.csv"

    def writer(path):
        path.write_text("partial")
        raise RuntimeError("boom")

    with pytest.raises(RuntimeError, match="boom"):
        atomic_write(target, writer)
    assert os.listdir(tmp_path) == []


def test_atomic_write_failure_keeps_the_old_file(tmp_path):
    target = tmp_path / "out.csv"
    target.write_text("old")
    with pytest.raises(KeyboardInterrupt), atomic_open(target) as fh:
        fh.write("new, partial")
        raise KeyboardInterrupt
    assert target.read_text() == "old"
    assert os.listdir(tmp_path) == ["out.csv"]


def test_os_error_while_writing_becomes_output_error(tmp_path):
    def writer(path):
        raise PermissionError(13, "Permission denied")

    with pytest.raises(OutputError, match="cannot write .*x.csv.*Permission denied"):
        atomic_write(tmp_path / "x.csv", writer)
    assert os.listdir(tmp_path) == []


@pytest.mark.parametrize(
    ("relative", "reason"),
    [
        ("missing/out.csv", "does not exist"),
        ("afile/out.csv", "does not exist"),  # the parent is a regular file
        (".", "is a folder"),
    ],
)
def test_unwritable_paths_raise_output_error_quoting_the_path(tmp_path, relative, reason):
    (tmp_path / "afile").write_text("x")
    target = tmp_path / relative
    with pytest.raises(OutputError) as info:
        atomic_write(target, lambda p: p.write_text("data"))
    assert repr(str(target)) in str(info.value) and reason in str(info.value)
    assert isinstance(info.value, OSError)
    assert sorted(os.listdir(tmp_path)) == ["afile"]


@pytest.mark.skipif(hasattr(os, "geteuid") and os.geteuid() == 0, reason="root can write anywhere")
def test_read_only_folder(tmp_path):
    folder = tmp_path / "ro"
    folder.mkdir()
    folder.chmod(0o500)
    try:
        with pytest.raises(OutputError, match="is not writable"):
            check_writable(folder / "x.csv")
    finally:
        folder.chmod(0o700)


def test_dumps_config_round_trips_every_preset_and_a_fourier_control():
    """dumps_config writes what loads_config reads back, float for float (shortest repr)."""
    import rollerracer as rr
    from rollerracer.io import dumps_config, loads_config

    configs = [rr.preset(name).as_config() for name in rr.preset_names()]
    fourier = rr.Fourier(Omega=0.7, a0=0.1, cos=[1 / 3, 1e-17], sin=[-2.5e300])
    configs.append({**configs[0], "control": fourier.as_dict(),
                    "description": 'quotes " and \\ and a line\nbreak, é'})
    for config in configs:
        assert loads_config(dumps_config(config)) == config


@pytest.mark.parametrize(
    "config, fragment",
    [({"t_end": float("nan")}, "t_end = nan"), ({"params": {"M": True}}, "M = True"),
     ({"nonsense": 1.0}, "'nonsense'")],
)
def test_dumps_config_refuses_what_it_cannot_write(config, fragment):
    from rollerracer.io import dumps_config

    with pytest.raises(ConfigError, match=fragment.replace("(", r"\(")):
        dumps_config(config)


# --- found by the hostile fuzz of the CLI (issue 18) ------------------------------------------
def test_keyboard_interrupt_inside_a_netcdf_write_leaves_no_temporary(tmp_path, monkeypatch):
    """Ctrl-C while xarray writes (a partial file on disk): the temporary is removed."""
    import xarray as xr

    import rollerracer as rr
    from rollerracer.presets import preset

    fig3 = preset("fig3")
    run = rr.simulate(fig3.params, fig3.control, 1.0, samples=5)

    def interrupted(self, path, *args, **kwargs):
        with open(path, "wb") as fh:
            fh.write(b"CDF\x01 partial")
        raise KeyboardInterrupt

    monkeypatch.setattr(xr.Dataset, "to_netcdf", interrupted)
    with pytest.raises(KeyboardInterrupt):
        run.to_netcdf(tmp_path / "x.nc")
    assert os.listdir(tmp_path) == []


def test_ctrl_c_as_the_temporary_is_created_leaves_nothing(tmp_path, monkeypatch):
    """SIGINT delivered the moment mkstemp has made the file (before its name is returned):
    held until the name is known, then KeyboardInterrupt, and the file is removed."""
    import signal
    import tempfile

    real = tempfile.mkstemp

    def mkstemp_then_ctrl_c(*args, **kwargs):
        result = real(*args, **kwargs)
        os.kill(os.getpid(), signal.SIGINT)  # pending while held, else raised right here
        return result

    monkeypatch.setattr(tempfile, "mkstemp", mkstemp_then_ctrl_c)
    with pytest.raises(KeyboardInterrupt):
        atomic_write(tmp_path / "x.nc", lambda p: p.write_text("never"))
    assert os.listdir(tmp_path) == []


@pytest.mark.parametrize("value", ["1_000e-3", "1_0", "\u0660.\u0665", "\uff11", "0x10", "1e",
                                   ".", "1.5.2", "\u00b2", "\u0967"])
def test_parse_set_takes_plain_decimal_notation_only(value):
    """float() reads '1_000e-3', Arabic-Indic and full-width digits; --set does not."""
    with pytest.raises(ConfigError) as info:
        parse_set([f"alpha={value}"])
    assert repr(value) in str(info.value) and "plain decimal" in str(info.value)


@pytest.mark.parametrize(("text", "value"), [("-1.5e-3", -1.5e-3), ("+2", 2.0), ("1.", 1.0),
                                             (".5", 0.5), ("1E3", 1000.0), (" 7 ", 7.0)])
def test_parse_set_reads_plain_decimals(text, value):
    assert parse_set([f"alpha={text}"]) == {"alpha": value}


@pytest.mark.parametrize("text", ["inf", "-inf", "Infinity", "nan"])
def test_parse_set_leaves_inf_and_nan_to_the_consumer(text):
    """A servo's torque_limit may be inf: whether a key takes it is decided where it is used."""
    import math

    (parsed,) = parse_set([f"torque_limit={text}"]).values()
    assert math.isnan(parsed) if text == "nan" else math.isinf(parsed)


@pytest.mark.parametrize("text", ["x = " + "[" * 1000 + "]" * 1000,
                                  "a = " + "{b = " * 400 + "1" + "}" * 400])
def test_config_nested_too_deeply(tmp_path, text):
    from rollerracer.io import loads_config

    with pytest.raises(ConfigError, match="nested too deeply"):
        loads_config(text)
    with pytest.raises(ConfigError, match="deep.toml.*nested too deeply"):
        load_config(_write(tmp_path, text, "deep.toml"))


def test_a_file_name_too_long_for_the_temporary_is_refused_quoted_short(tmp_path):
    """The temporary '.NAME.XXXXXXXX.tmp' is 14 bytes longer than NAME: a 242-byte name does
    not fit a 255-byte limit; a 241-byte one does."""
    limit = os.pathconf(tmp_path, "PC_NAME_MAX")
    fits = "a" * (limit - 14 - 4) + ".csv"
    atomic_write(tmp_path / fits, lambda p: p.write_text("ok"))
    assert os.listdir(tmp_path) == [fits]
    with pytest.raises(OutputError) as info:
        check_writable(tmp_path / ("b" + fits))
    message = str(info.value)
    assert "too long" in message and f"{len(fits) + 1} characters" in message
    assert "b" + fits not in message and len(message) < 320  # quoted shortened
