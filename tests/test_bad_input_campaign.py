"""The bad-input campaign: several hundred bad inputs over every command, generated
systematically (a second list beside tests/test_bad_input_catalogue.py, none of its cases
repeated).

The families (each a list below, summed in :data:`CASES`):

- every numeric or window option of every command given a wrong type or value (negative,
  zero, nan, inf, huge, empty, text; a window reversed, empty, outside the record);
- ``--set`` values of each command's config keys, likewise;
- every file input of every command given a file that does not exist, a folder, an empty
  file, a truncated one, a PNG, a CSV or a YAML where a Parquet is expected, a Parquet of
  another schema, a YAML of another kind, cut short, garbled, with keys missing, with
  wrong types in keys, with duplicate keys;
- CSVs that lie (wrong delimiter, header only, one row, all NaN, text in numbers, ragged
  rows, BOM, CRLF, latin-1, gzip, stamps going back or repeated, giant jitter) and
  mappings with wrong keys or values;
- the environment variables SINSCLI_MEMORY_LIMIT and SINSCLI_SCHEDULER_TIMEOUT;
- options that contradict each other, missing and extra arguments;
- outputs that are inputs, folders, unwritable, of the wrong extension, or '-'.

Each case states the exit code (1 bad data or config, 2 usage, 0 only for an input that is
fine, then ``check`` verifies the result), a fragment the one-line message must contain
(the file, column, key or option at fault). The test asserts no traceback, no "internal
error", no numpy/pandas text in the message, a single ``Error:`` line (after click's
Usage lines for exit 2), and that nothing was left behind in the output folder nor in the
case's folder (no new file, no hidden temporary, no lock).
"""

from __future__ import annotations

import gzip
import re
import shutil
from dataclasses import dataclass, field
from pathlib import Path
from typing import Callable

import numpy as np
import pytest
import yaml
from click.testing import CliRunner

from sinscli.cli.main import cli
from tests.bad_input_makers import both, previous, snapshot, text, yaml_edit

REPO = Path(__file__).resolve().parents[1]


@dataclass(frozen=True)
class Case:
    id: str
    argv: tuple[str, ...]
    code: int
    fragment: str
    make: Callable | None = None
    env: dict = field(default_factory=dict)
    check: Callable | None = None          # check(out_dir, result, inputs) for exit 0
    xfail: str | None = None
    patch: Callable | None = None          # patch(monkeypatch, out_dir): a fault injected
    leaves: tuple[str, ...] = ()           # outputs a refusal writes by design (documented)


# ------------------------------------------------------------------ shared valid inputs
STAND = {"name": "st", "sample_rate_hz": 50.0, "gyro_kind": "increment",
         "accel_kind": "specific_force",
         "segments": [{"kind": "static", "duration_s": 4.0},
                      {"kind": "rotation", "duration_s": 1.0, "rate_deg_s": [0, 0, 90]},
                      {"kind": "static", "duration_s": 2.0}]}


@pytest.fixture(scope="module")
def inputs(tmp_path_factory) -> Path:
    """Valid artefacts of every kind (read only by the cases)."""
    d = tmp_path_factory.mktemp("campaign_inputs")
    runner = CliRunner()

    def ok(*args):
        res = runner.invoke(cli, [str(a) for a in args], catch_exceptions=False)
        assert res.exit_code == 0, res.output

    (d / "st.yaml").write_text(yaml.safe_dump(STAND))
    ok("simulate", "motion", "--set", "duration=1", "-o", d / "imu.parquet", "-q")
    ok("simulate", "calibration", "-c", REPO / "configs/calibration/six_position.yaml",
       "--set", "sample_rate_hz=5", "--seed", 1, "-o", d / "session.parquet", "-q")
    ok("calibrate", d / "session.parquet", "-o", d / "cal.yaml", "-q")
    ok("integrate", d / "imu.parquet", "-o", d / "att.parquet", "-q")
    ok("simulate", "stand", "-c", d / "st.yaml", "--seed", 1, "-o", d / "st.parquet", "-q")
    ok("align", d / "st.parquet", "--window", "0:3", "--latitude-deg", 50, "-o",
       d / "al.yaml", "-q")
    mems = yaml.safe_load((REPO / "configs/noise/static_mems.yaml").read_text())
    mems["positions"][0]["duration_s"] = 120
    mems["sample_rate_hz"] = 20.0
    (d / "mems.yaml").write_text(yaml.safe_dump(mems))
    ok("simulate", "calibration", "-c", d / "mems.yaml", "--seed", 1, "-o", d / "mems.parquet",
       "-q")
    ok("noise", d / "mems.parquet", "-o", d / "noise.yaml", "-q")
    ok("sweep-coning", "-c", REPO / "configs/thesis/fig5.yaml", "--method", "SAKS3h4",
       "--set", "mu.points=3", "-o", d / "sweep.parquet", "-q")
    shutil.copy(REPO / "configs/advise/example.yaml", d / "env.yaml")
    shutil.copy(REPO / "configs/advise/costs.yaml", d / "costs.yaml")
    small_csv()(d, d, d)
    return d


# ------------------------------------------------------------------ bad-input writers
def copied(src: str, name: str, edit: Callable[[bytes], bytes] | None = None):
    """A copy of a shared input ``src`` as {case}/``name``, its bytes edited."""
    def make(case, out, inp):
        data = (inp / src).read_bytes()
        (case / name).write_bytes(edit(data) if edit else data)
    return make


def folder(name: str):
    def make(case, out, inp):
        (case / name).mkdir()
    return make


def duplicate_first_key(data: bytes) -> bytes:
    """The YAML text with its first top-level key repeated at the end, another value."""
    lines = data.decode().splitlines()
    first = next(line for line in lines if line and not line.startswith(("#", " ", "-")))
    key = first.split(":")[0]
    return (data.decode().replace("end: true\n", "") + f"{key}: duplicated\nend: true\n").encode()


PNG = b"\x89PNG\r\n\x1a\n" + b"\x00" * 64

CSV_HEADER = "time_ms,gx,gy,gz,ax,ay,az"


def csv_rows(n=40, h_ms=20):
    return [f"{k * h_ms},{0.01 * k:.2f},0,-1,0,0,1.0" for k in range(n)]


def small_csv(edit_mapping=None, edit_csv=None, name="rec.csv", csv_bytes=None):
    """A 40-row CSV (deg/s, g, ms stamps at 50 Hz) and its mapping, optionally broken."""
    def make(case, out, inp):
        csv = CSV_HEADER + "\n" + "\n".join(csv_rows()) + "\n"
        if edit_csv:
            csv = edit_csv(csv)
        p = case / name
        if csv_bytes is not None:
            p.write_bytes(csv_bytes(csv))
        else:
            p.write_text(csv)
        mapping = {"columns": {"gyro": ["gx", "gy", "gz"], "accel": ["ax", "ay", "az"],
                               "time": "time_ms"},
                   "gyro_unit": "deg/s", "accel_unit": "g", "time_unit": "ms"}
        if edit_mapping:
            edit_mapping(mapping)
        if isinstance(mapping, dict) and mapping.get("__raw__"):
            (case / "map.yaml").write_text(mapping["__raw__"])
        else:
            (case / "map.yaml").write_text(yaml.safe_dump(mapping))
    return make


def _wrote(name):
    def check(out, res, inp):
        assert (out / name).is_file() and (out / name).stat().st_size > 0
    return check


OUT = "{out}/o.parquet"
OUTY = "{out}/o.yaml"
FIG5 = "{repo}/configs/thesis/fig5.yaml"
SIX = "{repo}/configs/calibration/six_position.yaml"
AKS = "{repo}/configs/thesis/calibration_accel_aks05.yaml"
NAV = "{repo}/configs/alignment/navigation.yaml"
ASTUDY = "{repo}/configs/alignment/study.yaml"
ALLAN = "{repo}/configs/noise/allan.yaml"

# the base command line of each command, with its valid inputs; an option added at the end
BASE = {
    "simulate-motion": ("simulate", "motion", "--set", "duration=0.2", "-o", OUT),
    "simulate-calibration": ("simulate", "calibration", "-c", SIX, "--set", "sample_rate_hz=2",
                             "-o", OUT),
    "simulate-stand": ("simulate", "stand", "-c", "{in}/st.yaml", "-o", OUT),
    "import": ("import", "{in}/rec.csv", "--map", "{in}/map.yaml", "-o", OUT),
    "calibrate": ("calibrate", "{in}/session.parquet", "-o", OUTY),
    "calibrate-study": ("calibrate", "--study", "-c", AKS, "--set", "runs=2", "-o", OUT),
    "calibrate-apply": ("calibrate", "apply", "{in}/cal.yaml", "{in}/session.parquet", "-o",
                        OUT),
    "align": ("align", "{in}/st.parquet", "--latitude-deg", "50", "-o", OUTY),
    "align-study": ("align", "--study", "-c", ASTUDY, "--set", "runs=2", "-o", OUTY),
    "integrate": ("integrate", "{in}/imu.parquet", "-o", OUT),
    "integrate-st": ("integrate", "{in}/st.parquet", "-o", OUT),
    "sweep-coning": ("sweep-coning", "-c", FIG5, "--method", "SAKS3h4", "--set", "mu.points=3",
                     "-o", OUT),
    "noise": ("noise", "{in}/mems.parquet", "-o", OUTY),
    "report": ("report", "{in}", "-o", "{out}/r"),
    "plot": ("plot", "{in}/att.parquet", "-o", "{out}/f.png"),
    "export": ("export", "{in}/att.parquet", "-o", "{out}/e.csv"),
    "advise": ("advise", "-e", "{in}/env.yaml", "-o", OUTY),
    "methods": ("methods",),
    "info": ("info",),
}


def cmd_of(case_id: str) -> str:
    return case_id.split(":")[0]


# ------------------------------------------------------------------ 1. option values
#: (command, option, values, extra args after the value, expected code, fragment)
NUMBERS = ["-1", "0", "nan", "inf", "1e400", "", "abc"]
OPTION_VALUES = [
    ("integrate", "--every", ["-1", "0", "nan", "", "abc", "1.5"], (), 2, "--every"),
    ("integrate", "--batch-rows", ["-1", "0", "nan", "", "abc"], (), 2, "--batch-rows"),
    ("integrate", "--coning-window", ["-1", "nan", "inf", "", "abc"], ("--coning-compensation",),
     2, "--coning-window"),
    ("integrate", "--latitude-deg", ["nan", "inf", "-91", "", "abc"], ("--earth-rate",), 2,
     "--latitude-deg"),
    ("integrate", "--section", [""], (), 1, "--section"),
    ("integrate", "-m", [""], (), 1, "--method"),
    ("integrate", "--columns", ["", ",,"], (), 2, "--columns"),
    ("align", "--heading-deg", ["nan", "inf", "abc", "", "1e400"], (), 2, "--heading-deg"),
    ("align", "--accel-bias-mg", ["-1", "nan", "inf", "abc"], (), 2, "--accel-bias-mg"),
    ("align", "--gyro-bias-deg-h", ["-1", "nan", "inf", "abc"], (), 2, "--gyro-bias-deg-h"),
    ("align", "--seed", ["-1"], (), 2, "--seed"),
    ("advise", "--budget-deg-h", ["-1", "0", "nan", "inf", "abc"], (), 2, "--budget-deg-h"),
    ("advise", "--rates-hz", ["", "0", "-100", "nan", "inf", "abc"], (), 2, "--rates-hz"),
    ("advise", "--rows", ["-1", "abc"], (), 2, "--rows"),
    ("advise", "--frequency-limit", ["nope"], (), 1, "nope"),
    ("import", "--fill-gaps", ["-1", "abc", "nan", "1.5"], (), 2, "--fill-gaps"),
    ("calibrate-study", "--batch", ["-1", "abc", "nan"], (), 2, "--batch"),
    ("calibrate-study", "--seed", ["-1", "abc", "1.5"], (), 2, "--seed"),
    ("simulate-calibration", "--seed", ["-1", "abc", "1e400"], (), 2, "--seed"),
    ("simulate-stand", "--seed", ["-1", "abc"], (), 2, "--seed"),
    ("export", "--angles", ["grad"], (), 2, "--angles"),
    ("export", "--format", ["xml"], (), 2, "--format"),
    ("export", "--columns", ["", ",", "nope", "t,t"], (), 2, "--columns"),
    ("calibrate", "--method", ["nope"], (), 2, "--method"),
    ("methods", "--equation", ["nope"], (), 2, "--equation"),
]

WINDOWS = {"reversed": "5:1", "nan": "nan:1", "text": "a:b", "one-number": "1", "empty": "",
           "inf": "0:inf", "negative": "-5:-1", "zero-length": "1:1"}
WINDOW_OPTIONS = [
    ("integrate", "--window", ()),
    ("integrate-st", "--bias-window", ()),
    ("integrate", "--estimate-mounting", ()),
    ("align", "--window", ()),
    ("noise", "--window", ()),
]


def _slug(v: str) -> str:
    return {"": "empty", "-1": "neg", "0": "zero", "1e400": "huge", "-91": "neg91",
            "-100": "neg100", "1.5": "fraction", ",,": "commas", "100,,200": "empty-item",
            "time,time": "twice", "t,t": "twice"}.get(v, v)


def option_cases():
    out = []
    for cmd, opt, values, extra, code, frag in OPTION_VALUES:
        for v in values:
            out.append(Case(f"{cmd}:{opt.lstrip('-')}-{_slug(v)}",
                            (*BASE[cmd], *extra, opt, v), code, frag))
    for cmd, opt, extra in WINDOW_OPTIONS:
        for name, v in WINDOWS.items():
            code, frag = 2, opt
            if name == "negative":          # a time before the record: read, then refused
                code = 1
                frag = {"integrate-st": "--bias-window -5:-1 s: lies outside",
                        "align": "window -5:-1 s lies outside",
                        "noise": "window -5:-1 s lies outside"}.get(cmd, f"{opt} -5:-1 s:")
            out.append(Case(f"{cmd}:{opt.lstrip('-')}-{name}", (*BASE[cmd], *extra, opt, v),
                            code, frag))
    return out


# vectors of numbers
VECTOR_CASES = [
    Case("integrate:initial-euler-nan", (*BASE["integrate"], "--initial-euler-deg", "nan", "0",
                                         "0"), 2, "--initial-euler-deg"),
    Case("integrate:initial-euler-inf", (*BASE["integrate"], "--initial-euler-deg", "0", "inf",
                                         "0"), 2, "--initial-euler-deg"),
    Case("integrate:initial-euler-text", (*BASE["integrate"], "--initial-euler-deg", "a", "0",
                                          "0"), 2, "--initial-euler-deg"),
    Case("integrate:initial-euler-too-few", ("integrate", "{in}/imu.parquet",
                                             "--initial-euler-deg", "0", "0"), 2,
         "--initial-euler-deg"),
    Case("integrate:initial-quaternion-nan", (*BASE["integrate"], "--initial-quaternion",
                                              "nan", "0", "0", "0"), 2, "--initial-quaternion"),
    Case("integrate:initial-quaternion-zero", (*BASE["integrate"], "--initial-quaternion",
                                               "0", "0", "0", "0"), 1, "--initial-quaternion"),
    Case("integrate:initial-quaternion-inf", (*BASE["integrate"], "--initial-quaternion",
                                              "inf", "0", "0", "0"), 2, "--initial-quaternion"),
    Case("integrate:initial-dcm-nan", (*BASE["integrate"], "--initial-dcm", *["nan"] * 9), 2,
         "--initial-dcm"),
    Case("integrate:initial-dcm-not-orthogonal", (*BASE["integrate"], "--initial-dcm",
                                                  "2", "0", "0", "0", "2", "0", "0", "0", "2"),
         1, "--initial-dcm"),
    Case("integrate:initial-dcm-reflection", (*BASE["integrate"], "--initial-dcm",
                                              "-1", "0", "0", "0", "1", "0", "0", "0", "1"),
         1, "--initial-dcm"),
    Case("integrate:initial-dcm-eight", ("integrate", "{in}/imu.parquet", "--initial-dcm",
                                         *["0"] * 8), 2, "--initial-dcm"),
    Case("integrate:mounting-nan", (*BASE["integrate"], "--mounting-euler-deg", "nan", "0",
                                    "0"), 2, "--mounting-euler-deg"),
    Case("integrate:mounting-inf", (*BASE["integrate"], "--mounting-euler-deg", "0", "0",
                                    "inf"), 2, "--mounting-euler-deg"),
    Case("align:latitude-nan", ("align", "{in}/st.parquet", "--latitude-deg", "nan", "-o",
                                OUTY), 2, "--latitude-deg"),
    Case("align:latitude-inf", ("align", "{in}/st.parquet", "--latitude-deg", "inf", "-o",
                                OUTY), 2, "--latitude-deg"),
    Case("align:latitude-above-90", ("align", "{in}/st.parquet", "--latitude-deg", "91", "-o",
                                     OUTY), 2, "--latitude-deg"),
    Case("align:latitude-text", ("align", "{in}/st.parquet", "--latitude-deg", "north", "-o",
                                 OUTY), 2, "--latitude-deg"),
    Case("integrate:window-outside", (*BASE["integrate"], "--window", "100:200"), 1,
         "--window"),
    Case("align:window-outside", (*BASE["align"], "--window", "100:200"), 1,
         "window 100:200 s lies outside the record (time stamps 0.02 to 7 s)"),
    Case("noise:window-outside", (*BASE["noise"], "--window", "1000:2000"), 1,
         "window 1000:2000 s lies outside the record"),
    Case("integrate:columns-twice-fine", (*BASE["integrate"], "--columns", "time,time"), 0, "",
         check=lambda out, res, inp: _columns_are(out / "o.parquet", ["t"])),
    Case("advise:rates-hz-empty-item-too-slow", (*BASE["advise"], "--rates-hz", "100,,200"), 1,
         "--rates-hz"),
    Case("noise:section-unknown", (*BASE["noise"], "--section", "nope"), 1, "nope"),
    Case("noise:section-empty", (*BASE["noise"], "--section", ""), 2, "--section"),
    Case("noise:section-commas", (*BASE["noise"], "--section", ",,"), 2, "--section"),
]

# ------------------------------------------------------------------ 2. --set values
SET_VALUES = [
    ("simulate-motion", "duration", ["nan", "inf", "-1", "0", "", "1e400", "[1]"]),
    ("simulate-motion", "sample_interval", ["0", "-0.01", "nan", "inf", "abc"]),
    ("simulate-motion", "motion.theta_m_deg", ["nan", "-inf", "abc"]),
    ("simulate-motion", "motion.omega_hz", ["-1", "nan", "0"]),
    ("simulate-motion", "motion.kind", ["spiral", "", "1"]),
    ("simulate-calibration", "sample_rate_hz", ["nan", "inf", "0", "abc", ""]),
    ("simulate-calibration", "transition_s", ["-1", "nan", "abc"]),
    ("simulate-calibration", "accel.bias", ["abc", "[1, 2]", "[nan, 0, 0]"]),
    ("simulate-calibration", "site.latitude_deg", ["nan", "100"]),
    ("simulate-stand", "sample_rate_hz", ["nan", "0", "-50", "inf"]),
    ("simulate-stand", "segments", ["[]", "abc", "[{{kind: spin}}]",
                                    "[{{kind: static, duration_s: -1}}]",
                                    "[{{kind: static, duration_s: .nan}}]",
                                    "[{{kind: static, duration_s: 0}}]"]),
    ("simulate-stand", "gyro_kind", ["counts"]),
    ("sweep-coning", "mu.points", ["0", "-1", "nan", "1.5", "abc"]),
    ("sweep-coning", "mu.min", ["0", "-1", "nan", "inf"]),
    ("sweep-coning", "periods", ["0", "nan", "-3"]),
    ("calibrate-study", "runs", ["nan", "abc", "1.5", "-5"]),
    ("align-study", "runs", ["0", "nan", "abc"]),
    ("noise", "per_octave", ["0", "-1", "nan", "abc"]),
    ("noise", "confidence", ["0", "1", "1.5", "nan"]),
    ("noise", "sensors", ["[]", "[magnetometer]", "abc"]),
    ("noise", "terms", ["[]", "[pink]"]),
]


def set_cases():
    out = []
    for cmd, key, values in SET_VALUES:
        for v in values:
            slug = _slug(v).replace("{{", "").replace("}}", "").replace(" ", "")
            out.append(Case(f"{cmd}:set-{key}-{slug}", (*BASE[cmd], "--set", f"{key}={v}"), 1,
                            f"--set {key}={v}"))
    return out


# ------------------------------------------------------------------ 3. file inputs
#: the bad kinds of a file where a Parquet is expected: (name, file name, make)
def parquet_kinds(src: str):
    return [
        ("missing", "no.parquet", None),
        ("folder", "dir.parquet", folder("dir.parquet")),
        ("empty", "e.parquet", text("e.parquet", b"")),
        ("truncated", "t.parquet", copied(src, "t.parquet", lambda b: b[:len(b) // 2])),
        ("garbled", "g.parquet", copied(src, "g.parquet",
                                        lambda b: b[:200] + bytes(256) + b[456:])),
        ("png", "p.parquet", text("p.parquet", PNG)),
        ("csv", "c.parquet", text("c.parquet", CSV_HEADER + "\n1,2,3,4,5,6,7\n")),
        ("yaml", "y.parquet", copied("cal.yaml", "y.parquet")),
    ]


#: (command, argv with {F} for the file, the valid source, fragment besides the name, code
#: per kind override, another schema's Parquet)
PARQUET_INPUTS = [
    ("info", ("info", "{F}"), "imu.parquet", None),
    ("integrate", ("integrate", "{F}", "-o", OUT), "imu.parquet", "att.parquet"),
    ("calibrate", ("calibrate", "{F}", "-o", OUTY), "session.parquet", "att.parquet"),
    ("calibrate-apply", ("calibrate", "apply", "{in}/cal.yaml", "{F}", "-o", OUT),
     "session.parquet", "att.parquet"),
    ("align", ("align", "{F}", "--latitude-deg", "50", "-o", OUTY), "st.parquet",
     "att.parquet"),
    ("noise", ("noise", "{F}", "-o", OUTY), "mems.parquet", "sweep.parquet"),
    ("plot", ("plot", "{F}", "-o", "{out}/f.png"), "att.parquet", None),
    ("export", ("export", "{F}", "-o", "{out}/e.csv"), "att.parquet", None),
    ("advise-from-record", ("advise", "-e", "{in}/env.yaml", "--from-record", "{F}", "-o",
                            OUTY), "imu.parquet", "att.parquet"),
    ("integrate-continue-from", ("integrate", "{in}/imu.parquet", "--continue-from", "{F}",
                                 "-o", OUT), "att.parquet", "imu.parquet"),
]


def file_cases():
    out = []
    for cmd, argv, src, other in PARQUET_INPUTS:
        for kind, name, make in parquet_kinds(src):
            code = 2 if kind in ("folder",) else 1
            # what the file is, in the message's own words (not pyarrow's)
            frag = name + {"missing": ": no such file",
                           "empty": ": not a readable Parquet file (it is empty: 0 bytes)",
                           "truncated": ": not a readable Parquet file (a Parquet file cut "
                                        "short",
                           "garbled": ": not a readable Parquet file (a damaged Parquet "
                                      "file: ",
                           "png": ": not a readable Parquet file (it is a PNG image)",
                           "csv": ": not a readable Parquet file (it is text, a CSV file",
                           "yaml": ": not a readable Parquet file (it is text, a YAML "
                                   "file"}.get(kind, "")
            out.append(Case(f"{cmd}:input-{kind}",
                            tuple(a.replace("{F}", "{case}/" + name) for a in argv), code, frag,
                            make))
        if other:
            out.append(Case(f"{cmd}:input-other-schema",
                            tuple(a.replace("{F}", "{case}/x.parquet") for a in argv), 1,
                            "x.parquet", copied(other, "x.parquet")))
    for cmd, argv, src, frag_kind in YAML_INPUTS:
        for kind, name, make in yaml_kinds(src):
            code, frag = (2 if kind == "folder" else 1), name
            if kind == "parquet":
                frag += ": not a text (UTF-8) file: it is a Parquet file"
            elif kind == "png":
                frag += ": not a text (UTF-8) file: it is a PNG image"
            elif kind == "empty" and cmd in EMPTY_ARTEFACT:
                frag += ": empty (no YAML key in it)"
            if cmd == "info-yaml" and kind == "other-kind":
                code, frag = 0, "kind 'noise_terms', version 1"     # info shows any kind
            if cmd == "integrate-coning-model" and kind == "missing":
                code = 2                       # checked with the options, before reading
            if cmd == "simulate-stand-config" and kind == "empty":
                code, frag = 0, ""             # an empty config: every key its default
            out.append(Case(f"{cmd}:yaml-{kind}",
                            tuple(a.replace("{F}", "{case}/" + name) for a in argv), code, frag,
                            make))
    return out


def yaml_kinds(src: str):
    kinds = [
        ("missing", "no.yaml", None),
        ("folder", "dir.yaml", folder("dir.yaml")),
        ("empty", "e.yaml", text("e.yaml", "")),
        ("garbled", "g.yaml", text("g.yaml", b"\x00\x01\x02\xff\xfe binary")),
        ("cut-mid-line", "t.yaml", copied(src, "t.yaml", lambda b: b[:len(b) // 2])),
        ("parquet", "p.yaml", copied("imu.parquet", "p.yaml")),
        ("png", "i.yaml", text("i.yaml", PNG)),
        ("scalar", "s.yaml", text("s.yaml", "42\n")),
        ("duplicate-key", "d.yaml", copied(src, "d.yaml", duplicate_first_key)),
        ("tab-indented", "tab.yaml", copied(src, "tab.yaml", lambda b: re.sub(
            rb"\n  (?=[a-z_]+:)", b"\n\t", b, count=1))),
    ]
    wrong = {"cal.yaml": "noise.yaml", "al.yaml": "cal.yaml", "noise.yaml": "al.yaml",
             "st.yaml": "cal.yaml", "env.yaml": "cal.yaml", "costs.yaml": "noise.yaml",
             "map.yaml": "cal.yaml", "sweep.fits.yaml": "cal.yaml", "six.yaml": "noise.yaml",
             "fig5.yaml": "al.yaml", "aks.yaml": "al.yaml"}
    kinds.append(("other-kind", "k.yaml", copied(wrong[src], "k.yaml")))
    return kinds


#: the YAML inputs that are artefacts (a kind: key), not configs: an empty one is said so
EMPTY_ARTEFACT = {"info-yaml", "calibrate-apply-cal", "integrate-calibration",
                  "integrate-alignment", "align-calibration", "advise-costs",
                  "integrate-coning-model"}

YAML_INPUTS = [
    ("info-yaml", ("info", "{F}"), "cal.yaml", None),
    ("calibrate-apply-cal", ("calibrate", "apply", "{F}", "{in}/session.parquet", "-o", OUT),
     "cal.yaml", None),
    ("integrate-calibration", ("integrate", "{in}/st.parquet", "--calibration", "{F}", "-o",
                               OUT), "cal.yaml", None),
    ("integrate-alignment", ("integrate", "{in}/st.parquet", "--alignment", "{F}", "-o", OUT),
     "al.yaml", None),
    ("align-calibration", ("align", "{in}/st.parquet", "--latitude-deg", "50",
                           "--calibration", "{F}", "-o", OUTY), "cal.yaml", None),
    ("simulate-stand-config", ("simulate", "stand", "-c", "{F}", "-o", OUT), "st.yaml", None),
    ("advise-environment", ("advise", "-e", "{F}", "-o", OUTY), "env.yaml", None),
    ("advise-costs", ("advise", "-e", "{in}/env.yaml", "--costs", "{F}", "-o", OUTY),
     "costs.yaml", None),
    ("import-map", ("import", "{in}/rec.csv", "--map", "{F}", "-o", OUT), "map.yaml", None),
    ("integrate-coning-model", ("integrate", "{in}/imu.parquet", "--coning-compensation",
                                "{F}", "-o", OUT), "sweep.fits.yaml", None),
]

def _setkey(path: str, value):
    """An edit setting the dotted ``path`` (``a.b[0]``) of a YAML document to ``value``
    (:data:`_DROP`: removing it)."""
    def edit(doc):
        parts = re.findall(r"[^.\[\]]+|\[\d+\]", path)
        node = doc
        for part in parts[:-1]:
            node = node[int(part[1:-1])] if part.startswith("[") else node[part]
        last = parts[-1]
        key = int(last[1:-1]) if last.startswith("[") else last
        if value is _DROP:
            node.pop(key)
        else:
            node[key] = value
    return edit


_DROP = object()
NAN = float("nan")
EYE2 = [[1.0, 0.0], [0.0, 1.0]]
ZERO3 = [[0.0] * 3 for _ in range(3)]

#: keys of YAML artefacts and configs missing or of the wrong type: (input of YAML_INPUTS,
#: case name, dotted key, value or _DROP, fragment of the message)
KEY_EDITS = [
    ("integrate-calibration", "gyro-bias-missing", "gyro.bias", _DROP, "gyro.bias"),
    ("integrate-calibration", "gyro-bias-text", "gyro.bias", "abc", "gyro.bias"),
    ("integrate-calibration", "gyro-bias-two", "gyro.bias", [0.0, 0.0], "gyro.bias"),
    ("integrate-calibration", "gyro-bias-nan", "gyro.bias", [NAN, 0.0, 0.0], "gyro.bias"),
    ("integrate-calibration", "gyro-matrix-singular", "gyro.matrix", ZERO3, "gyro.matrix"),
    ("integrate-calibration", "gyro-matrix-2x2", "gyro.matrix", EYE2, "gyro.matrix"),
    ("align-calibration", "accel-bias-text", "accel.bias", "abc", "accel.bias"),
    ("integrate-calibration", "units-unknown", "units.gyro", "furlong/s", "furlong/s"),
    ("integrate-calibration", "kind-missing", "kind", _DROP, "kind"),
    ("integrate-calibration", "version-text", "version", "one", "version"),
    ("integrate-calibration", "version-newer", "version", 99, "version 99"),
    ("calibrate-apply-cal", "accel-matrix-text", "accel.matrix", "identity", "accel.matrix"),
    ("calibrate-apply-cal", "accel-bias-inf", "accel.bias", [float("inf"), 0.0, 0.0],
     "accel.bias"),
    ("integrate-alignment", "quaternion-missing", "quaternion", _DROP, "quaternion"),
    ("integrate-alignment", "quaternion-three", "quaternion", [1.0, 0.0, 0.0], "quaternion"),
    ("integrate-alignment", "quaternion-not-unit", "quaternion", [2.0, 0.0, 0.0, 0.0],
     "quaternion"),
    ("integrate-alignment", "quaternion-text", "quaternion", "abc", "quaternion"),
    ("integrate-alignment", "quaternion-nan", "quaternion", [NAN, 0.0, 0.0, 0.0], "quaternion"),
    ("integrate-alignment", "latitude-text", "latitude_deg", "north", "latitude_deg"),
    ("integrate-alignment", "latitude-100", "latitude_deg", 100.0, "latitude_deg"),
    ("integrate-alignment", "window-missing", "window", _DROP, "window"),
    ("integrate-alignment", "frame-unknown", "frame", "xyz", "frame"),
    ("integrate-coning-model", "fits-missing", "fits", _DROP, "fits"),
    ("integrate-coning-model", "fits-empty", "fits", {}, "fits"),
    ("integrate-coning-model", "fits-text", "fits", "abc", "fits"),
    ("advise-environment", "components-empty", "components", [], "components"),
    ("advise-environment", "components-text", "components", "abc", "components"),
    ("advise-environment", "frequency-negative", "components[0].frequency_hz", -12.0,
     "frequency_hz"),
    ("advise-environment", "theta-text", "components[0].theta_deg", "big", "theta_deg"),
    ("advise-environment", "budget-negative", "budget_deg_h", -1.0, "budget_deg_h"),
    ("advise-environment", "budget-nan", "budget_deg_h", NAN, "budget_deg_h"),
    ("advise-environment", "rates-empty", "rates_hz", [], "rates_hz"),
    ("advise-environment", "rates-text", "rates_hz", ["fast"], "rates_hz"),
    ("advise-environment", "costs-missing-file", "costs", "nope.yaml", "nope.yaml"),
    ("advise-costs", "ns-per-sample-missing", "ns_per_sample", _DROP, "ns_per_sample"),
    ("advise-costs", "ns-per-sample-text", "ns_per_sample", "abc", "ns_per_sample"),
    ("advise-costs", "compensation-negative", "compensation_ns_per_sample", -1.0,
     "compensation_ns_per_sample"),
    ("simulate-stand-config", "duration-text", "segments[0].duration_s", "long", "duration_s"),
    ("simulate-stand-config", "rate-two", "segments[1].rate_deg_s", [0, 90], "rate_deg_s"),
    ("simulate-stand-config", "kind-unknown", "segments[1].kind", "wobble", "wobble"),
    ("simulate-stand-config", "rate-text", "sample_rate_hz", "fast", "sample_rate_hz"),
]


def key_cases():
    inputs = {cmd: (argv, src) for cmd, argv, src, _ in YAML_INPUTS}
    out = [
        # a calibration of one triad is one (an accelerometer study's); info describes a
        # YAML without checking its coefficients (the commands that apply it do)
        Case("align-calibration:key-gyro-missing-accel-only-fine",
             tuple(a.replace("{F}", "{case}/k.yaml") for a in inputs["align-calibration"][0]),
             0, "", yaml_edit("cal.yaml", "k.yaml", _setkey("gyro", _DROP)),
             check=_wrote("o.yaml")),
        Case("align-calibration:key-gyro-and-accel-missing",
             tuple(a.replace("{F}", "{case}/k.yaml") for a in inputs["align-calibration"][0]),
             1, "k.yaml: damaged calibration artefact: missing key 'accel' or 'gyro'",
             yaml_edit("cal.yaml", "k.yaml", lambda d: (d.pop("gyro"), d.pop("accel")))),
        Case("info-yaml:key-gyro-bias-missing-shown", ("info", "{case}/k.yaml"), 0,
             "kind 'calibration'", yaml_edit("cal.yaml", "k.yaml", _setkey("gyro.bias", _DROP))),
    ]
    for cmd, name, key, value, frag in KEY_EDITS:
        argv, src = inputs[cmd]
        out.append(Case(f"{cmd}:key-{name}",
                        tuple(a.replace("{F}", "{case}/k.yaml") for a in argv), 1, frag,
                        yaml_edit(src, "k.yaml", _setkey(key, value))))
    return out


# ------------------------------------------------------------------ 4. recordings that lie
IMPORT = ("import", "{case}/rec.csv", "--map", "{case}/map.yaml", "-o", OUT)


def _lines(edit):
    def e(csv):
        lines = csv.splitlines()
        return "\n".join(edit(lines)) + "\n"
    return e


def _stamps(fn):
    """Edit the time column (ms) of the rows."""
    def e(csv):
        lines = csv.splitlines()
        rows = [r.split(",") for r in lines[1:]]
        stamps = fn([int(r[0]) for r in rows])
        return "\n".join([lines[0]] + [",".join([str(s)] + r[1:]) for s, r in
                                       zip(stamps, rows)]) + "\n"
    return e


def _set(i, v):
    def f(s):
        s = list(s)
        s[i] = v
        return s
    return f


def _imported_rows(n):
    def check(out, res, inp):
        from sinscli.io import read_table

        t = read_table(out / "o.parquet")
        assert len(t.data) == n
        assert np.allclose(np.diff(t.data["t"]), 0.02)
    return check


def _rows(path, n):
    from sinscli.io import read_table

    assert len(read_table(path).data) == n


def _map(**changes):
    def edit(m):
        for k, v in changes.items():
            if v is _DROP:
                m.pop(k)
            else:
                m[k] = v
    return edit

RECORDING_CASES = [
    Case("import:csv-semicolon-sniffed-fine", IMPORT, 0, "",
         small_csv(edit_csv=lambda c: c.replace(",", ";")), check=_imported_rows(40)),
    Case("import:csv-semicolon-declared-comma", IMPORT, 1, "rec.csv",
         small_csv(edit_csv=lambda c: c.replace(",", ";"),
                   edit_mapping=_map(csv={"delimiter": ","}))),
    Case("import:csv-header-only", IMPORT, 1, "rec.csv",
         small_csv(edit_csv=lambda c: c.splitlines()[0] + "\n")),
    Case("import:csv-one-row", IMPORT, 1, "rec.csv",
         small_csv(edit_csv=_lines(lambda ls: ls[:2]))),
    Case("import:csv-two-rows-fine", IMPORT, 0, "",
         small_csv(edit_csv=_lines(lambda ls: ls[:3])), check=_imported_rows(2)),
    Case("import:csv-empty", IMPORT, 1, "rec.csv", small_csv(edit_csv=lambda c: "")),
    Case("import:csv-blank-lines", IMPORT, 1, "rec.csv", small_csv(edit_csv=lambda c: "\n\n\n")),
    Case("import:csv-all-nan", IMPORT, 1, "gx",
         small_csv(edit_csv=_lines(lambda ls: [ls[0]] + [
             ",".join([r.split(",")[0]] + ["nan"] * 6) for r in ls[1:]]))),
    Case("import:csv-text-in-gyro", IMPORT, 1, "gy",
         small_csv(edit_csv=_lines(lambda ls: ls[:10] + [ls[10].replace(",0,-1", ",zero,-1")]
                                   + ls[11:]))),
    Case("import:csv-empty-field", IMPORT, 1, "ax",
         small_csv(edit_csv=_lines(lambda ls: ls[:10] + [ls[10].replace(",-1,0,", ",-1,,")]
                                   + ls[11:]))),
    Case("import:csv-ragged-long", IMPORT, 1, "line 12",
         small_csv(edit_csv=_lines(lambda ls: ls[:11] + [ls[11] + ",7,8"] + ls[12:]))),
    Case("import:csv-ragged-short", IMPORT, 1, "line 12",
         small_csv(edit_csv=_lines(lambda ls: ls[:11] + [ls[11].rsplit(",", 2)[0]] + ls[12:]))),
    Case("import:csv-bom", IMPORT, 0, "", small_csv(csv_bytes=lambda c: b"\xef\xbb\xbf"
                                                    + c.encode()), check=_imported_rows(40)),
    Case("import:csv-crlf", IMPORT, 0, "", small_csv(csv_bytes=lambda c: c.replace(
        "\n", "\r\n").encode()), check=_imported_rows(40)),
    Case("import:csv-latin1-header", IMPORT, 1, "rec.csv",
         small_csv(edit_mapping=lambda m: m["columns"].update(time="zeit_ms°"),
                   edit_csv=lambda c: c.replace("time_ms", "zeit_ms°", 1),
                   csv_bytes=lambda c: c.encode("latin-1"))),
    Case("import:csv-gzip-named-csv-fine", IMPORT, 0, "",
         small_csv(csv_bytes=lambda c: gzip.compress(c.encode())), check=_imported_rows(40)),
    Case("import:csv-stamp-goes-back", IMPORT, 1, "goes back",
         small_csv(edit_csv=_stamps(_set(20, 100)))),
    Case("import:csv-stamp-repeated", IMPORT, 1, "repeats",
         small_csv(edit_csv=_stamps(_set(20, 380)))),
    # steps alternating 32 and 8 ms: read as a 125 Hz record with a gap every other step
    Case("import:csv-giant-jitter", IMPORT, 1, "gap(s) in time column 'time_ms'",
         small_csv(edit_csv=_stamps(lambda s: [v + (12 if k % 2 else 0)
                                               for k, v in enumerate(s)]))),
    Case("import:csv-jitter-within-tolerance-fine", IMPORT, 0, "",
         small_csv(edit_csv=_stamps(lambda s: [v + (4 if k % 2 else 0)
                                               for k, v in enumerate(s)])),
         check=lambda out, res, inp: _rows(out / "o.parquet", 40)),
    Case("import:csv-stamps-all-equal", IMPORT, 1, "time_ms",
         small_csv(edit_csv=_stamps(lambda s: [0] * len(s)))),
    Case("import:csv-stamps-negative-step-everywhere", IMPORT, 1, "time_ms",
         small_csv(edit_csv=_stamps(lambda s: s[::-1]))),
    Case("import:csv-duplicate-column", IMPORT, 1, "gx",
         small_csv(edit_csv=lambda c: c.replace("gy", "gx", 1))),
    # 40 samples of slow turns: deg/s declared rad/s cannot be told from the data
    Case("import:csv-gyro-units-undetectable-fine", IMPORT, 0, "", small_csv(
        edit_mapping=_map(gyro_unit="rad/s")), check=_imported_rows(40)),
    Case("import:csv-accel-declared-m-s2", IMPORT, 1, "accel_unit",
         small_csv(edit_mapping=_map(accel_unit="m/s^2"))),
    Case("import:csv-time-declared-s", IMPORT, 1, "time_unit",
         small_csv(edit_mapping=_map(time_unit="s"))),
    Case("import:csv-time-declared-ns", IMPORT, 1, "time_unit 'ns'",
         small_csv(edit_mapping=_map(time_unit="ns"))),
    Case("import:csv-is-a-folder", ("import", "{case}/d.csv", "--map", "{case}/map.yaml", "-o",
                                    OUT), 1, "d.csv: is a folder", both(small_csv(), folder("d.csv"))),
    Case("import:csv-missing", ("import", "{case}/none.csv", "--map", "{case}/map.yaml", "-o",
                                OUT), 1, "none.csv", small_csv()),
    Case("import:parquet-as-recording", ("import", "{in}/imu.parquet", "--map",
                                         "{case}/map.yaml", "-o", OUT), 1, "imu.parquet",
         small_csv()),
    Case("import:png-as-recording", ("import", "{case}/r.png", "--map", "{case}/map.yaml",
                                     "-o", OUT), 1, "r.png", both(small_csv(), text("r.png", PNG))),
    Case("import:guess-empty-csv", ("import", "{case}/e.csv", "--guess"), 1, "e.csv",
         text("e.csv", "")),
    Case("import:guess-png", ("import", "{case}/r.png", "--guess"), 1, "r.png",
         text("r.png", PNG)),
    Case("import:guess-missing", ("import", "{case}/none.csv", "--guess"), 1, "none.csv"),
    Case("import:guess-header-only", ("import", "{case}/rec.csv", "--guess"), 1, "rec.csv",
         small_csv(edit_csv=lambda c: c.splitlines()[0] + "\n")),
    # the mapping's keys and values
    Case("import:map-unknown-key", IMPORT, 1, "gyro_units",
         small_csv(edit_mapping=_map(gyro_units="deg/s"))),
    Case("import:map-gyro-two-columns", IMPORT, 1, "columns.gyro",
         small_csv(edit_mapping=lambda m: m["columns"].update(gyro=["gx", "gy"]))),
    Case("import:map-gyro-a-string", IMPORT, 1, "columns.gyro",
         small_csv(edit_mapping=lambda m: m["columns"].update(gyro="gx"))),
    Case("import:map-gyro-same-column", IMPORT, 1, "gx",
         small_csv(edit_mapping=lambda m: m["columns"].update(gyro=["gx", "gx", "gx"]))),
    Case("import:map-gyro-is-accel", IMPORT, 1, "ax",
         small_csv(edit_mapping=lambda m: m["columns"].update(gyro=["ax", "ay", "az"]))),
    Case("import:map-columns-missing", IMPORT, 1, "columns",
         small_csv(edit_mapping=_map(columns=_DROP))),
    Case("import:map-columns-a-list", IMPORT, 1, "columns",
         small_csv(edit_mapping=_map(columns=["gx", "gy"]))),
    Case("import:map-gyro-unit-number", IMPORT, 1, "gyro_unit",
         small_csv(edit_mapping=_map(gyro_unit=5))),
    Case("import:map-gyro-unit-missing", IMPORT, 1, "gyro_unit",
         small_csv(edit_mapping=_map(gyro_unit=_DROP))),
    Case("import:map-time-unit-missing", IMPORT, 1, "time_unit",
         small_csv(edit_mapping=_map(time_unit=_DROP))),
    Case("import:map-time-column-missing", IMPORT, 1, "rec.csv",
         small_csv(edit_mapping=lambda m: m["columns"].update(time="nope"))),
    Case("import:map-no-time-no-rate", IMPORT, 1, "sample_rate_hz",
         small_csv(edit_mapping=lambda m: m["columns"].pop("time"))),
    Case("import:map-rate-negative", IMPORT, 1, "sample_rate_hz",
         small_csv(edit_mapping=lambda m: (m["columns"].pop("time"),
                                           m.update(sample_rate_hz=-50)))),
    Case("import:map-rate-nan", IMPORT, 1, "sample_rate_hz",
         small_csv(edit_mapping=lambda m: (m["columns"].pop("time"),
                                           m.update(sample_rate_hz=float("nan"))))),
    Case("import:map-rate-text", IMPORT, 1, "sample_rate_hz",
         small_csv(edit_mapping=lambda m: (m["columns"].pop("time"),
                                           m.update(sample_rate_hz="fast")))),
    Case("import:map-rate-and-time", IMPORT, 1, "sample_rate_hz",
         small_csv(edit_mapping=_map(sample_rate_hz=100))),
    Case("import:map-is-a-list", IMPORT, 1, "map.yaml",
         small_csv(edit_mapping=lambda m: m.update(__raw__="- a\n- b\n"))),
    Case("import:map-empty-mapping", IMPORT, 1, "map.yaml",
         small_csv(edit_mapping=lambda m: m.update(__raw__="{}\n"))),
    Case("import:map-delimiter-two-chars", IMPORT, 1, "csv.delimiter",
         small_csv(edit_mapping=_map(csv={"delimiter": ";;"}))),
    Case("import:map-header-rows-negative", IMPORT, 1, "csv.header_rows",
         small_csv(edit_mapping=_map(csv={"header_rows": -1}))),
    Case("import:map-dialect-not-a-key", IMPORT, 1, "unknown key 'dialect'",
         small_csv(edit_mapping=_map(dialect={"delimiter": ";"}))),
    Case("import:map-encoding-unknown", IMPORT, 1, "csv.encoding",
         small_csv(edit_mapping=_map(csv={"encoding": "klingon"}))),
    Case("import:map-gyro-range-negative", IMPORT, 1, "gyro_range",
         small_csv(edit_mapping=_map(gyro_range_deg_s=-400))),
    Case("import:map-jitter-tolerance-nan", IMPORT, 1, "jitter_tolerance",
         small_csv(edit_mapping=_map(time_base={"jitter_tolerance": float("nan")}))),
    # 'source' is free text (where the recording came from), not a file read
    Case("import:map-source-free-text-fine", IMPORT, 0, "",
         small_csv(edit_mapping=_map(source="other.csv")), check=_imported_rows(40)),
    Case("import:fill-gaps-without-gap-fine", (*IMPORT, "--fill-gaps", "2"), 0, "",
         small_csv(), check=_imported_rows(40)),
    Case("import:sort-fixes-swapped", (*IMPORT, "--sort"), 0, "",
         small_csv(edit_csv=_lines(lambda ls: ls[:5] + [ls[6], ls[5]] + ls[7:])),
         check=_imported_rows(40)),
    Case("import:map-calibration-yaml", ("import", "{case}/rec.csv", "--map", "{in}/cal.yaml",
                                         "-o", OUT), 1, "cal.yaml", small_csv()),
    Case("import:map-config-yaml", ("import", "{case}/rec.csv", "--map", FIG5, "-o", OUT), 1,
         "fig5.yaml", small_csv()),
]

# ------------------------------------------------------------------ 5. environment
ENV_VALUES = {"text": "lots", "negative": "-1", "zero": "0", "empty": "", "bad-suffix": "1X",
              "nan": "nan", "inf": "inf"}
TIMEOUT_VALUES = {"negative": "-1", "zero": "0", "nan": "nan", "inf": "inf", "empty": ""}


def env_cases():
    out = []
    for name, v in ENV_VALUES.items():
        for cmd in ("simulate-motion", "integrate"):
            # a value that does not parse is a usage error (README, Shared options); an
            # empty one is no limit, as the variable unset
            code, frag = (0, "") if name == "empty" else (2, f"SINSCLI_MEMORY_LIMIT={v!r}")
            out.append(Case(f"{cmd}:memory-limit-{name}", BASE[cmd], code, frag,
                            env={"SINSCLI_MEMORY_LIMIT": v},
                            check=_wrote("o.parquet") if code == 0 else None))
    out.append(Case("info:memory-limit-huge-fine", ("info", "{in}/imu.parquet"), 0, "schema",
                    env={"SINSCLI_MEMORY_LIMIT": "1T"}))
    # noise and export stream the record (bounded memory, a batch): not estimated
    out.append(Case("noise:memory-limit-tiny-streamed-fine", BASE["noise"], 0, "",
                    env={"SINSCLI_MEMORY_LIMIT": "1K"}, check=_wrote("o.yaml")))
    out.append(Case("export:memory-limit-tiny-streamed-fine", BASE["export"], 0, "",
                    env={"SINSCLI_MEMORY_LIMIT": "1K"}, check=_wrote("e.csv")))
    out.append(Case("calibrate:memory-limit-tiny", BASE["calibrate"], 1,
                    "session.parquet: 1.8e+03 samples read whole: the run needs about",
                    env={"SINSCLI_MEMORY_LIMIT": "1K"}))
    out.append(Case("calibrate:memory-limit-ample-fine", BASE["calibrate"], 0, "",
                    env={"SINSCLI_MEMORY_LIMIT": "1G"}, check=_wrote("o.yaml")))
    out.append(Case("align:memory-limit-tiny", BASE["align"], 1,
                    "samples read whole: the run needs about",
                    env={"SINSCLI_MEMORY_LIMIT": "1K"}))
    for name, v in TIMEOUT_VALUES.items():
        frag = (f"SINSCLI_SCHEDULER_TIMEOUT={v!r}: give a number of seconds > 0" if v else
                "--scheduler tcp://127.0.0.1:9: no Dask scheduler answered within 10 s")
        out.append(Case(f"sweep-coning:scheduler-timeout-{name}",
                        (*BASE["sweep-coning"], "--scheduler", "tcp://127.0.0.1:9"), 1,
                        frag, env={"SINSCLI_SCHEDULER_TIMEOUT": v}))
    return out


# ------------------------------------------------------------------ 6. contradictions, arguments
def _imported_static(case, out, inp):
    """{case}/o.parquet: a static 20 s recording (100 Hz) imported from a CSV."""
    rows = [f"{k * 10},0.001,0.002,0,0,0,1.0" for k in range(2000)]
    (case / "s.csv").write_text(CSV_HEADER + "\n" + "\n".join(rows) + "\n")
    (case / "m.yaml").write_text(yaml.safe_dump({
        "columns": {"gyro": ["gx", "gy", "gz"], "accel": ["ax", "ay", "az"], "time": "time_ms"},
        "gyro_unit": "deg/s", "accel_unit": "g", "time_unit": "ms"}))
    res = CliRunner().invoke(cli, ["import", str(case / "s.csv"), "--map", str(case / "m.yaml"),
                                   "-o", str(case / "o.parquet"), "-q"], catch_exceptions=False)
    assert res.exit_code == 0, res.output


CONTRADICTION_CASES = [
    Case("integrate:window-and-section", ("integrate", "{in}/session.parquet", "--window",
                                          "0:1", "--section", "x_p", "-o", OUT), 2,
         "--window"),
    Case("integrate:dcm-and-quaternion", (*BASE["integrate"], "--initial-quaternion", "1", "0",
                                          "0", "0", "--initial-dcm", "1", "0", "0", "0", "1",
                                          "0", "0", "0", "1"), 2, "--initial"),
    Case("integrate:euler-and-quaternion", (*BASE["integrate"], "--initial-euler-deg", "0", "0",
                                            "0", "--initial-quaternion", "1", "0", "0", "0"), 2,
         "--initial"),
    Case("integrate:continue-and-truth", (*BASE["integrate"], "--continue-from",
                                          "{in}/att.parquet", "--initial", "truth"), 2,
         "--continue-from"),
    Case("integrate:alignment-bias-without-alignment", (*BASE["integrate"], "--alignment-bias"),
         2, "--alignment-bias"),
    Case("integrate:coning-window-without-compensation", (*BASE["integrate"], "--coning-window",
                                                          "0.5"), 2, "--coning-window"),
    Case("integrate:mounting-twice", (*BASE["integrate"], "--mounting-euler-deg", "0", "0", "0",
                                      "--estimate-mounting", "0:1"), 2, "mounting"),
    Case("integrate:no-earth-rate-with-latitude", (*BASE["integrate"], "--no-earth-rate",
                                                   "--latitude-deg", "50"), 2,
         "--latitude-deg"),
    Case("noise:window-and-section", (*BASE["noise"], "--window", "0:10", "--section", "hold"),
         2, "--window"),
    Case("noise:detect-and-window", (*BASE["noise"], "--detect", "--window", "0:10"), 2,
         "--detect"),
    Case("align:heading-deg-and-unknown", (*BASE["align"], "--heading-deg", "10", "--heading",
                                           "unknown"), 2, "--heading"),
    Case("align:study-and-record", ("align", "{in}/st.parquet", "--study", "-c", ASTUDY, "-o",
                                    OUTY), 2, "--study"),
    Case("align:study-without-config", ("align", "--study", "-o", OUTY), 2, "--config"),
    Case("align:no-record", ("align", "-o", OUTY), 2, "RECORD"),
    Case("align:calibration-and-bias", (*BASE["align"], "--calibration", "{in}/cal.yaml",
                                        "--accel-bias-mg", "1"), 2,
         "--accel-bias-mg 1: not counted: the expected accuracy counts"),
    # the stand session carries its sensors' error levels: a stated bias is not counted
    Case("align:stated-bias-on-a-stand-record", (*BASE["align"], "--gyro-bias-deg-h", "10"), 2,
         "--gyro-bias-deg-h 10: not counted: the expected accuracy counts record error levels"),
    # a recording with no sensor errors in it (imported): the stated bias is what counts
    Case("align:stated-bias-on-an-imported-record-fine", ("align", "{case}/o.parquet",
                                                          "--latitude-deg", "50",
                                                          "--gyro-bias-deg-h", "10", "-o",
                                                          "{out}/a.yaml"), 0, "",
         _imported_static, check=lambda out, res, inp: _stated_gyro(out / "a.yaml")),
    Case("calibrate:study-and-session", ("calibrate", "{in}/session.parquet", "--study", "-c",
                                         AKS, "-o", OUT), 2, "--study"),
    Case("calibrate:no-session", ("calibrate", "-o", OUTY), 2, "SESSION"),
    Case("calibrate:summary-without-study", (*BASE["calibrate"], "--summary", "{out}/s.yaml"),
         2, "--summary"),
    Case("calibrate:resume-without-study", (*BASE["calibrate"], "--resume"), 2, "--resume"),
    Case("calibrate:no-check-unknown", (*BASE["calibrate"], "--no-check", "nope"), 2,
         "--no-check"),
    Case("import:guess-and-map", ("import", "{in}/rec.csv", "--guess", "--map",
                                  "{in}/map.yaml"), 2, "--guess"),
    Case("import:fill-gaps-zero-fine", (*BASE["import"], "--fill-gaps", "0"), 0, "",
         check=_wrote("o.parquet")),
    Case("import:no-check-unknown", (*BASE["import"], "--no-check", "nope"), 2, "--no-check"),
    Case("import:topic-for-csv", (*BASE["import"], "--topic", "/imu"), 1,
         "rec.csv: --topic is for a ROS bag"),
    Case("import:no-recording-no-files", ("import", "--map", "{in}/map.yaml", "-o", OUT), 1,
         "map.yaml: names no files (files: ...); give the recording"),
    Case("export:format-against-extension", (*BASE["export"], "--format", "jsonl"), 2,
         "--format"),
    Case("advise:verify-with-no-environment", ("advise", "--verify", "-o", OUTY), 2,
         "--environment"),
    Case("advise:rows-without-budget", ("advise", "-e", "{in}/env.yaml", "--rows", "3",
                                        "--budget-deg-h", "0"), 2, "--budget-deg-h"),
    # nothing to resume and nothing to overwrite: the sweep runs
    Case("sweep-coning:resume-and-force-fine", (*BASE["sweep-coning"], "--resume", "--force"),
         0, "", check=_wrote("o.parquet")),
    Case("sweep-coning:method-unknown", ("sweep-coning", "-c", FIG5, "--method", "nope", "-o",
                                         OUT), 1, "nope"),
    Case("sweep-coning:no-config", ("sweep-coning", "-o", OUT), 1,
         "no --config given: give exactly one of keys 'mu' and 'frequency'"),
    Case("simulate-stand:no-config", ("simulate", "stand", "-o", OUT), 2, "--config"),
    Case("simulate-motion:no-output", ("simulate", "motion"), 2, "--output"),
    Case("integrate:no-output", ("integrate", "{in}/imu.parquet"), 2, "--output"),
    Case("noise:no-output", ("noise", "{in}/mems.parquet"), 2, "--output"),
    Case("plot:no-output", ("plot", "{in}/att.parquet"), 2, "--output"),
    Case("export:no-output", ("export", "{in}/att.parquet"), 2, "--output"),
    Case("info:no-artefact", ("info",), 2, "ARTEFACT"),
    Case("info:two-artefacts", ("info", "{in}/imu.parquet", "{in}/att.parquet"), 2,
         "unexpected extra argument"),
    Case("integrate:two-records", ("integrate", "{in}/imu.parquet", "{in}/st.parquet", "-o",
                                   OUT), 2, "unexpected extra argument"),
    Case("methods:extra-argument", ("methods", "poisson"), 2, "unexpected extra argument"),
    Case("plot:extra-argument", (*BASE["plot"], "{in}/imu.parquet"), 2,
         "unexpected extra argument"),
    Case("export:unknown-option", (*BASE["export"], "--delimiter", ";"), 2, "--delimiter"),
    Case("report:no-output", ("report", "{in}"), 2, "--output"),
    Case("report:run-dir-is-file", ("report", "{in}/imu.parquet", "-o", "{out}/r"), 1,
         "imu.parquet"),
    Case("report:item-empty", (*BASE["report"], "--item", ""), 1, "item"),
    Case("calibrate-apply:one-argument", ("calibrate", "apply", "{in}/cal.yaml", "-o", OUT), 2,
         "RECORD"),
    Case("calibrate-apply:swapped", ("calibrate", "apply", "{in}/session.parquet",
                                     "{in}/cal.yaml", "-o", OUT), 1, "session.parquet"),
    # same units family and layout: a calibration applies to any record of the sensor
    Case("calibrate-apply:calibration-on-another-record-fine", ("calibrate", "apply",
                                                                "{in}/cal.yaml",
                                                                "{in}/imu.parquet", "-o", OUT),
         0, "", check=_wrote("o.parquet")),
    Case("simulate:unknown-subcommand", ("simulate", "flight", "-o", OUT), 2, "flight"),
    Case("unknown-command", ("fly",), 2, "fly"),
    Case("integrate:columns-time-only-fine", (*BASE["integrate"], "--columns", "time", "-q"), 0,
         "", check=lambda out, res, inp: _columns_are(out / "o.parquet", ["t"])),
    Case("export:stdout-fine", ("export", "{in}/att.parquet", "-o", "-", "--columns", "t"), 0,
         "t_s\n0.0\n"),
]


def _stated_gyro(path):
    doc = yaml.safe_load(path.read_text())
    assert "stated gyro bias 10 °/h" in yaml.safe_dump(doc, allow_unicode=True)


def _columns_are(path, cols):
    from sinscli.io import read_table

    assert list(read_table(path).data.columns) == cols


# ------------------------------------------------------------------ 7. outputs
#: (command, argv without -o, the extension, an input it reads)
OUTPUT_COMMANDS = [
    ("simulate-motion", ("simulate", "motion", "--set", "duration=0.2"), ".parquet", None),
    ("simulate-calibration", ("simulate", "calibration", "-c", SIX, "--set",
                              "sample_rate_hz=2"), ".parquet", None),
    ("simulate-stand", ("simulate", "stand", "-c", "{in}/st.yaml"), ".parquet", "{in}/st.yaml"),
    ("import", ("import", "{in}/rec.csv", "--map", "{in}/map.yaml"), ".parquet",
     "{in}/rec.csv"),
    ("calibrate", ("calibrate", "{in}/session.parquet"), ".yaml", "{in}/session.parquet"),
    ("calibrate-apply", ("calibrate", "apply", "{in}/cal.yaml", "{in}/session.parquet"),
     ".parquet", "{in}/cal.yaml"),
    ("align", ("align", "{in}/st.parquet", "--latitude-deg", "50"), ".yaml", "{in}/st.parquet"),
    ("integrate", ("integrate", "{in}/imu.parquet"), ".parquet", "{in}/imu.parquet"),
    ("sweep-coning", ("sweep-coning", "-c", FIG5, "--method", "SAKS3h4", "--set",
                      "mu.points=3"), ".parquet", None),
    ("noise", ("noise", "{in}/mems.parquet"), ".yaml", "{in}/mems.parquet"),
    ("plot", ("plot", "{in}/att.parquet"), ".png", "{in}/att.parquet"),
    ("export", ("export", "{in}/att.parquet"), ".csv", "{in}/att.parquet"),
    ("advise", ("advise", "-e", "{in}/env.yaml"), ".yaml", "{in}/env.yaml"),
]


def unwritable(mp, out_dir):
    """The output folder may not be written (root ignores permission bits: os.access is
    patched, as the catalogue does)."""
    import os

    real = os.access

    def access(path, mode, *a, **k):
        if (mode & os.W_OK) and Path(path).resolve() == out_dir.resolve():
            return False
        return real(path, mode, *a, **k)
    mp.setattr(os, "access", access)


def disk_full(mp, out_dir):
    """Every Parquet and text write fails as on a full disk (after its temporary exists)."""
    import errno

    def full(*a, **k):
        raise OSError(errno.ENOSPC, "No space left on device")
    mp.setattr("pyarrow.parquet.write_table", full)
    mp.setattr("pyarrow.parquet.ParquetWriter.write_table", full)
    mp.setattr(Path, "write_text", full)


def output_cases():
    out = []
    for cmd, argv, ext, _ in OUTPUT_COMMANDS:
        if cmd not in ("sweep-coning", "export", "plot"):  # the catalogue's; streamed text
            out.append(Case(f"{cmd}:disk-full", (*argv, "-o", f"{{out}}/o{ext}"), 1,
                            "No space left on device", patch=disk_full))
    for cmd, argv, ext, an_input in OUTPUT_COMMANDS:
        if cmd != "simulate-motion":                       # the catalogue's
            out.append(Case(f"{cmd}:output-folder-unwritable", (*argv, "-o", f"{{out}}/o{ext}"),
                            1, "output folder {out} is not writable", patch=unwritable))
        out.append(Case(f"{cmd}:output-wrong-extension", (*argv, "-o", "{out}/o.txt"), 2,
                        "o.txt"))
        out.append(Case(f"{cmd}:output-no-extension", (*argv, "-o", "{out}/o"), 2, "{out}/o"))
        if cmd != "export":
            out.append(Case(f"{cmd}:output-dash", (*argv, "-o", "-"), 2, "'-'"))
        out.append(Case(f"{cmd}:output-folder-missing", (*argv, "-o", f"{{out}}/no/o{ext}"), 1,
                        "{out}/no"))
        out.append(Case(f"{cmd}:output-exists", (*argv, "-o", f"{{out}}/o{ext}"), 1,
                        f"o{ext}: output exists", previous(f"o{ext}")))
        out.append(Case(f"{cmd}:output-parent-is-file", (*argv, "-o", f"{{out}}/f/o{ext}"), 1,
                        "output folder {out}/f is a file, not a folder", previous("f")))
        out.append(Case(f"{cmd}:output-empty-name", (*argv, "-o", ""), 2,
                        "'-o'" if cmd == "export" else "'' is an empty file name"))
        if an_input is not None and cmd != "integrate":      # integrate's: the catalogue's
            out.append(Case(f"{cmd}:output-is-input", (*argv, "-o", an_input, "--force"),
                            *((2, "the extension says the format") if cmd == "export" else
                              (1, "the same file as the input"))))
    return out


EXTRA_OUTPUT_CASES = [
    Case("noise:curve-is-output", (*BASE["noise"], "--curve", OUTY), 1, "the same file"),
    Case("noise:curve-wrong-extension", (*BASE["noise"], "--curve", "{out}/c.csv"), 2, "c.csv"),
    Case("noise:curve-is-input", (*BASE["noise"], "--curve", "{in}/mems.parquet", "--force"), 1,
         "the same file as the input"),
    Case("advise:table-wrong-extension", (*BASE["advise"], "--table", "{out}/t.csv"), 2, "t.csv"),
    Case("advise:figure-wrong-extension", (*BASE["advise"], "--figure", "{out}/f.jpg"), 2,
         "f.jpg"),
    Case("advise:figure-dash", (*BASE["advise"], "--figure", "-"), 2, "'-'"),
    Case("advise:table-is-costs", (*BASE["advise"], "--costs", "{in}/costs.yaml", "--table",
                                   "{in}/costs.yaml", "--force"), 1,
         "costs.yaml: the same file as the input"),
    Case("calibrate-study:summary-is-output", (*BASE["calibrate-study"], "--summary", OUT), 1,
         "the same file"),
    Case("calibrate-study:summary-wrong-extension", (*BASE["calibrate-study"], "--summary",
                                                     "{out}/s.txt"), 2, "s.txt"),
    Case("simulate-calibration:stand-states-is-output", (*BASE["simulate-calibration"],
                                                         "--stand-states", OUT), 1,
         "the same file"),
    Case("simulate-calibration:csv-wrong-extension", (*BASE["simulate-calibration"], "--csv",
                                                      "{out}/raw.parquet"), 2,
         "--csv needs an 'output:' block"),
    Case("simulate-calibration:csv-dash", (*BASE["simulate-calibration"], "--csv", "-"), 2,
         "'-'"),
    Case("sweep-coning:fits-wrong-extension", (*BASE["sweep-coning"], "--fits", "{out}/f.json"),
         2, "f.json"),
    Case("sweep-coning:fits-is-config", (*BASE["sweep-coning"], "--fits", FIG5, "--force"), 1,
         "the same file as the input"),
    Case("report:output-is-a-file", ("report", "{in}", "-o", "{out}/r.txt"), 2,
         "r.txt' is a file", previous("r.txt")),
    Case("export:jsonl-to-dash-fine", ("export", "{in}/imu.parquet", "-o", "-", "--format",
                                       "jsonl", "--columns", "t"), 0, '{{"t_s": 0.01}}'),
]

# ------------------------------------------------------------------ 8. what a command takes
KIND_CASES = [
    Case("plot:calibration-yaml-fine", ("plot", "{in}/cal.yaml", "-o", "{out}/f.png"), 0,
         "", check=_wrote("f.png")),
    Case("plot:alignment-yaml", ("plot", "{in}/al.yaml", "-o", "{out}/f.png"), 1,
         "of kind 'alignment' has no figure"),
    Case("plot:stand-states", ("plot", "{in}/session.stand.parquet", "-o", "{out}/f.png"), 1,
         "session.stand.parquet"),
    Case("plot:csv-recording", ("plot", "{in}/rec.csv", "-o", "{out}/f.png"), 1, "rec.csv"),
    Case("plot:allan-curve-fine", ("plot", "{in}/noise.curve.parquet", "-o", "{out}/f.svg"), 0,
         "", check=_wrote("f.svg")),
    Case("plot:empty-title-fine", (*BASE["plot"], "--title", ""), 0, "", check=_wrote("f.png")),
    Case("export:calibration-yaml", ("export", "{in}/cal.yaml", "-o", "{out}/e.csv"), 1,
         "cal.yaml"),
    Case("export:csv-recording", ("export", "{in}/rec.csv", "-o", "{out}/e.csv"), 1, "rec.csv"),
    Case("export:degrees-fine", ("export", "{in}/imu.parquet", "-o", "{out}/e.csv", "--angles",
                                 "deg", "--columns", "t,gyro_x"), 0, "",
         check=lambda out, res, inp: _header(out / "e.csv", "t_s,gyro_x_deg")),
    Case("info:csv-recording", ("info", "{in}/rec.csv"), 1, "rec.csv"),
    Case("info:npz-archive", ("info", "{repo}/configs/real/vqf_imu_data.npz"), 1,
         "vqf_imu_data.npz"),
    Case("info:config-yaml-fine", ("info", FIG5), 0, "no 'kind' key"),
    Case("info:json-yaml-fine", ("info", "--json", "{in}/cal.yaml"), 0, '"kind": "calibration"'),
    Case("info:show-config-yaml-without-config", ("info", "--show-config", "{in}/costs.yaml"), 1,
         "costs.yaml"),
    Case("methods:json-equation-fine", ("methods", "--json", "--equation", "bortz"), 0,
         '"equation": "bortz"'),
    Case("report:empty-run-folder-fine", ("report", "{case}", "-o", "{out}/r"), 0, "",
         check=_wrote("r/index.html")),
    # README (report): the index is written, listing the item and why; exit 1 names it
    Case("report:item-missing-inputs", (*BASE["report"], "--item", "fig4_yaw_error"), 1,
         "1 report item(s) not built: fig4_yaw_error (missing)", leaves=("r",)),
    Case("report:output-is-an-input-file", ("report", "{in}", "-o", "{in}/imu.parquet"), 2,
         "imu.parquet"),
    Case("report:item-twice", (*BASE["report"], "--item", "nope", "--item", "nope"), 1, "nope"),
    # a session with time gaps between its holds: one hold, or several pooled, is uniform
    Case("noise:section-of-a-gapped-session-fine", ("noise", "{in}/session.parquet",
                                                    "--section", "z_p", "-o", OUTY), 0, "",
         check=_wrote("o.yaml")),
    Case("noise:sections-pooled-gapped-session-fine", ("noise", "{in}/session.parquet",
                                                       "--section", "z_p,x_p", "-o", OUTY), 0,
         "", check=_wrote("o.yaml")),
    Case("noise:window-across-a-gap", ("noise", "{in}/session.parquet", "--window", "0:400",
                                       "-o", OUTY), 1, "column 't' steps by 30.2 s at row 300"),
    Case("noise:whole-gapped-session", ("noise", "{in}/session.parquet", "-o", OUTY), 1,
         "column 't' steps by"),
    Case("noise:attitude-not-a-record", ("noise", "{in}/att.parquet", "-o", OUTY), 1,
         "schema is 'attitude', expected 'imu'"),
    Case("align:attitude-not-a-record", ("align", "{in}/att.parquet", "-o", OUTY), 1,
         "schema is 'attitude', expected 'imu'"),
    Case("align:moving-record-no-window", ("align", "{in}/imu.parquet", "--latitude-deg", "50",
                                           "-o", OUTY), 1, "imu.parquet"),
    Case("calibrate:record-without-sections", ("calibrate", "{in}/imu.parquet", "-o", OUTY), 1,
         "imu.parquet"),
    Case("calibrate:schedule-is-a-calibration", (*BASE["calibrate"], "--schedule",
                                                 "{in}/cal.yaml"), 1, "cal.yaml"),
    Case("calibrate:schedule-missing", (*BASE["calibrate"], "--schedule", "{case}/s.yaml"), 1,
         "s.yaml: no such file"),
    Case("calibrate:method-against-schedule", (*BASE["calibrate"], "--method", "spatial"), 1,
         "[with --method spatial on schedule six_position, whose method is six_position]"),
    Case("calibrate:ferraris-on-six-position", (*BASE["calibrate"], "--method", "ferraris"), 1,
         "[with --method ferraris on schedule six_position"),
    Case("sweep-coning:config-is-a-mapping", ("sweep-coning", "-c", "{in}/map.yaml", "-o", OUT),
         1, "map.yaml"),
    Case("simulate-motion:config-is-a-stand-session", ("simulate", "motion", "-c",
                                                       "{in}/st.yaml", "-o", OUT), 1,
         "st.yaml"),
    Case("simulate-calibration:config-is-fig5", ("simulate", "calibration", "-c", FIG5, "-o",
                                                 OUT), 1, "fig5.yaml"),
    Case("calibrate-study:config-is-a-schedule", ("calibrate", "--study", "-c", SIX, "-o", OUT),
         1, "six_position.yaml"),
    Case("align-study:config-is-navigation", ("align", "--study", "-c", NAV, "-o", OUTY), 1,
         "navigation.yaml"),
    Case("noise:config-is-fig5", (*BASE["noise"], "-c", FIG5), 1, "fig5.yaml"),
    Case("advise:environment-is-costs", ("advise", "-e", "{in}/costs.yaml", "-o", OUTY), 1,
         "costs.yaml"),
]


KIND_CASES += [
    Case("align-study:latitude-with-study", (*BASE["align-study"], "--latitude-deg", "50"), 2,
         "--latitude-deg does not apply to --study"),
    Case("align-study:window-with-study", (*BASE["align-study"], "--window", "0:10"), 2,
         "--window does not apply to --study"),
    Case("align-study:calibration-with-study", (*BASE["align-study"], "--calibration",
                                                "{in}/cal.yaml"), 2,
         "--calibration does not apply to --study"),
    Case("align-study:seed-negative", (*BASE["align-study"], "--seed", "-1"), 2, "--seed"),
    Case("align-study:set-runs-one", ("align", "--study", "-c", ASTUDY, "--set", "runs=1", "-o",
                                      OUTY), 1, "--set runs=1: key 'runs' must be >= 2"),
    Case("align-study:output-parquet", ("align", "--study", "-c", ASTUDY, "--set", "runs=2",
                                        "-o", OUT), 2, "o.parquet"),
    Case("align-study:output-exists", (*BASE["align-study"],), 1, "o.yaml: output exists",
         previous("o.yaml")),
    Case("align-study:config-missing", ("align", "--study", "-c", "{case}/no.yaml", "-o", OUTY),
         1, "no.yaml: no such file"),
    Case("report:output-empty-folder-fine", (*BASE["report"],), 0, "",
         lambda c, o, i: (o / "r").mkdir(), check=_wrote("r/index.html")),
    Case("report:output-holds-files", (*BASE["report"],), 1, "r",
         lambda c, o, i: ((o / "r").mkdir(), (o / "r" / "notes.txt").write_text("mine"))),
    Case("report:output-empty-name", ("report", "{in}", "-o", ""), 2, "empty folder name"),
    Case("report:item-known-and-unknown", (*BASE["report"], "--item", "fig4_yaw_error",
                                           "--item", "nope"), 1, "unknown report item(s) ['nope']"),
    Case("report:output-dash", ("report", "{in}", "-o", "-"), 2, "'-'"),
    Case("methods:equation-empty", ("methods", "--equation", ""), 2, "--equation"),
    Case("methods:unknown-option", ("methods", "--all"), 2, "--all"),
    Case("methods:json-twice-fine", ("methods", "--json", "--json"), 0, '"name": '),
]


ROS = "{repo}/configs/ros/example_imu.bag"
KIND_CASES += [
    Case("import:bag-unknown-topic", ("import", ROS, "--topic", "/nope", "-o", OUT), 1, "/nope"),
    Case("import:bag-with-a-csv-mapping", ("import", ROS, "--map", "{in}/map.yaml", "-o", OUT), 1,
         "map.yaml: key 'accel_unit' does not apply to a ROS bag"),
    Case("import:bag-not-a-bag", ("import", "{case}/x.bag", "-o", OUT), 1, "x.bag",
         text("x.bag", "not a bag\n")),
    Case("import:bag-empty", ("import", "{case}/x.bag", "-o", OUT), 1, "x.bag",
         text("x.bag", b"")),
    Case("import:db3-not-sqlite", ("import", "{case}/x.db3", "-o", OUT), 1, "x.db3",
         text("x.db3", b"garbage" * 10)),
    Case("import:bag-folder-empty", ("import", "{case}/bagdir", "-o", OUT), 1,
         "bagdir: is a folder without metadata.yaml, not a ROS 2 bag folder", folder("bagdir")),
    Case("import:split-gaps-without-gaps-fine", (*BASE["import"], "--split-gaps"), 0, "",
         check=lambda out, res, inp: _rows(out / "o.seg1.parquet", 40)
         if (out / "o.seg1.parquet").exists() else _rows(out / "o.parquet", 40)),
    Case("import:guess-npz-fine", ("import", "{repo}/configs/real/vqf_imu_data.npz", "--guess"),
         0, "columns"),
    Case("import:no-recording-guess", ("import", "--guess"), 2, "RECORDING"),
]


def _header(path, first):
    assert path.read_text().splitlines()[0] == first


#: the whole campaign
CASES: list[Case] = (option_cases() + VECTOR_CASES + set_cases() + file_cases() + key_cases()
                     + RECORDING_CASES + env_cases() + CONTRADICTION_CASES + output_cases()
                     + EXTRA_OUTPUT_CASES + KIND_CASES)


#: text of numpy, pandas, pyarrow or python internals that a message must never show
LEAKS = ("np.float64(", "np.int64(", "np.str_(", "Error tokenizing data", "C error",
         "array must not contain infs or NaNs", "dtype", "pandas", "numpy", "ArrowInvalid",
         "pyarrow.lib", "KeyError", "TypeError", "ValueError", "AttributeError",
         "IndexError", "object has no attribute", "NoneType", "<class ", "internal error",
         "Traceback", "could not convert string to float", "magic bytes", "thrift",
         "snappy", "Could not open Parquet input source", "PosixPath(", "(got None)")


def run_case(case: Case, inputs: Path, tmp_path: Path, monkeypatch):
    case_dir, out = tmp_path / "case", tmp_path / "out"
    case_dir.mkdir()
    out.mkdir()
    if case.make is not None:
        case.make(case_dir, out, inputs)
    subst = {"in": str(inputs), "repo": str(REPO), "case": str(case_dir), "out": str(out)}
    argv = [a.format(**subst) for a in case.argv]
    before = snapshot(out), snapshot(case_dir), snapshot(inputs)
    for key, value in case.env.items():
        monkeypatch.setenv(key, value)
    if case.patch is not None:
        case.patch(monkeypatch, out)
    res = CliRunner().invoke(cli, argv, catch_exceptions=False)
    monkeypatch.undo()
    return res, before, (out, case_dir), subst


def test_campaign_is_large_and_unique():
    assert len(CASES) >= 300
    ids = [c.id for c in CASES]
    assert len(ids) == len(set(ids)), sorted(i for i in ids if ids.count(i) > 1)
    from tests.test_bad_input_catalogue import CASES as CATALOGUE

    # a case repeats one of the catalogue's when it runs the same command line on the same
    # shared inputs (the cases that write their own inputs differ by what they write)
    old = {(c.argv, tuple(sorted(c.env.items()))) for c in CATALOGUE
           if c.make is None and c.patch is None}
    assert not [c.id for c in CASES
                if c.make is None and (c.argv, tuple(sorted(c.env.items()))) in old]
    commands = {cmd_of(c.id).split("-")[0] for c in CASES}
    for command in ("simulate", "import", "calibrate", "align", "integrate", "sweep", "noise",
                    "report", "plot", "export", "advise", "methods", "info"):
        assert command in commands, command


def _params():
    for c in CASES:
        marks = [pytest.mark.xfail(strict=True, reason=c.xfail)] if c.xfail else []
        yield pytest.param(c, id=c.id, marks=marks)


@pytest.mark.parametrize("case", list(_params()))
def test_campaign(case: Case, inputs: Path, tmp_path: Path, monkeypatch):
    res, before, (out, case_dir), subst = run_case(case, inputs, tmp_path, monkeypatch)
    fragment = case.fragment.format(**subst)
    assert res.exit_code == case.code, res.output
    assert not any(t in res.output for t in LEAKS), res.output
    if case.code == 0:
        assert fragment in res.stdout, res.output
        if case.check is not None:
            case.check(out, res, inputs)
        return
    err = [line for line in res.stderr.splitlines() if line.strip()]
    if case.code == 2 or case.leaves:
        err = err[-1:]                       # after click's Usage lines (or report's list)
    assert len(err) == 1 and err[0].startswith("Error: "), res.output
    assert fragment in err[0], err[0]
    assert "Error" not in res.stdout
    after = snapshot(out)
    for name in case.leaves:                 # written on purpose beside the refusal
        after = {k: v for k, v in after.items() if k != name and not k.startswith(name + "/")}
    assert after == before[0]                # nothing new, nothing half-written, nothing lost
    assert snapshot(case_dir) == before[1]  # no temporary, no lock beside an input
    assert snapshot(inputs) == before[2]
