"""CSV dialects: the real Ferraris session written as semicolon, decimal-comma, tab,
blank-separated, commented, two-header-row, preamble and CRLF files imports into the very
same table as the shipped comma file (sniffed, or as the mapping says), and the values
equal numpy's reading of the shipped file. Bad layouts are refused naming what was read."""

from pathlib import Path

import numpy as np
import pytest
import yaml

from sinscli.calibration.session import import_schedule
from sinscli.errors import ArtefactError, ConfigError
from sinscli.recordings import importer


def import_recording(*args, **kwargs):
    """The importer as ``sinscli import`` calls it: with the calibration\'s reader of
    the schedule a mapping names."""
    return importer.import_recording(*args, resolve_schedule=import_schedule, **kwargs)

REPO = Path(__file__).resolve().parents[1]
REAL = REPO / "configs" / "real"
CSV = REAL / "example_ferraris_session.csv"
TEXT = CSV.read_text()
LINES = TEXT.splitlines()
HEAD, ROWS = LINES[0], LINES[1:]
RAW = np.loadtxt(CSV, delimiter=",", skiprows=1)
UNITS_ROW = "-,deg/s,deg/s,deg/s,m/s^2,m/s^2,m/s^2"


def _decimal_comma(line: str, sep: str) -> str:
    return sep.join(f.replace(".", ",") for f in line.split(","))


#: name -> (file text, mapping changes, what the sniffer must find)
VARIANTS = {
    "semicolon": ("\n".join(line.replace(",", ";") for line in LINES) + "\n", {},
                  {"delimiter": ";", "decimal": "."}),
    "semicolon-decimal-comma": ("\n".join(_decimal_comma(x, ";") for x in LINES) + "\n", {},
                                {"delimiter": ";", "decimal": ","}),
    "tab": ("\n".join(line.replace(",", "\t") for line in LINES) + "\n", {},
            {"delimiter": "\t"}),
    "tab-decimal-comma": ("\n".join(_decimal_comma(x, "\t") for x in LINES) + "\n", {},
                          {"delimiter": "\t", "decimal": ","}),
    "comments": ("# logger v1\n# device: BMI160-class\n\n" + HEAD + "\n"
                 + "\n".join(ROWS[:5000]) + "\n# a comment between the data\n\n"
                 + "\n".join(ROWS[5000:]) + "\n", {}, {"comment": ["#"], "header_rows": 1}),
    "percent-comments": ("% exported\n" + TEXT, {}, {"comment": ["%"]}),
    "two-header-rows": (HEAD + "\n" + UNITS_ROW + "\n" + "\n".join(ROWS) + "\n",
                        {"columns": {"gyro": ["gyr_x.deg/s", "gyr_y.deg/s", "gyr_z.deg/s"],
                                     "accel": ["acc_x.m/s^2", "acc_y.m/s^2", "acc_z.m/s^2"]}},
                        {"header_rows": 2}),
    "two-header-rows-name-row": (HEAD + "\n" + UNITS_ROW + "\n" + "\n".join(ROWS) + "\n",
                                 {"csv": {"header_rows": 2, "name_row": 0}}, {}),
    "merged-header": ("n,gyr,,,acc,,\n-,x,y,z,x,y,z\n" + "\n".join(ROWS) + "\n",
                      {"columns": {"gyro": ["gyr.x", "gyr.y", "gyr.z"],
                                   "accel": ["acc.x", "acc.y", "acc.z"]}}, {"header_rows": 2}),
    "blanks-no-header": ("\n".join("  ".join(r.split(",")) for r in ROWS) + "\n",
                         {"columns": {"gyro": ["col2", "col3", "col4"],
                                      "accel": ["col5", "col6", "col7"]}},
                         {"delimiter": "whitespace", "header_rows": 0}),
    "preamble": ("Logger v1.2, 2021\nDevice: BMI160; 102.4 Hz\n" + TEXT,
                 {"csv": {"skip_rows": 2}}, {"skip_rows": 2}),
    "crlf": ("\r\n".join(LINES) + "\r\n", {}, {"delimiter": ","}),
    "bom-and-given-dialect": ("\ufeff" + TEXT.replace(",", "|"),
                              {"csv": {"delimiter": "|", "header_rows": 1, "decimal": "."}},
                              {"delimiter": "|"}),
}


def mapping(tmp_path: Path, name: str, **changes) -> Path:
    doc = yaml.safe_load((REAL / "ferraris_mapping.yaml").read_text())
    doc["sections_json"] = str(REAL / doc["sections_json"])
    doc["schedule"] = str((REAL / doc["schedule"]).resolve())
    doc.update(changes)
    p = tmp_path / f"{name}.yaml"
    p.write_text(yaml.safe_dump(doc))
    return p


@pytest.fixture(scope="module")
def shipped():
    (one,) = import_recording(CSV, REAL / "ferraris_mapping.yaml")
    return one


def test_shipped_file_equals_numpy(shipped):
    d = shipped.data
    assert np.array_equal(d[["gyro_x", "gyro_y", "gyro_z"]].to_numpy(), np.radians(RAW[:, 1:4]))
    assert np.array_equal(d[["accel_x", "accel_y", "accel_z"]].to_numpy(), RAW[:, 4:7])
    assert shipped.meta["csv_dialect"] == {"delimiter": ",", "header_rows": 1, "comment": [],
                                           "skip_rows": 0, "decimal": ".",
                                           "sniffed": ["delimiter", "header_rows", "decimal",
                                                       "comment"]}


@pytest.mark.parametrize("name", sorted(VARIANTS))
def test_every_dialect_gives_the_same_table(name, shipped, tmp_path):
    text, changes, found = VARIANTS[name]
    csv = tmp_path / f"{name}.csv"
    with open(csv, "w", newline="", encoding="utf-8") as fh:
        fh.write(text)
    (one,) = import_recording(csv, mapping(tmp_path, name, **changes))
    assert one.data.equals(shipped.data), name
    drop = ("source", "mapping", "mapping_config", "csv_dialect", "time_base", "plausibility")
    assert {k: v for k, v in one.meta.items() if k not in drop} == \
        {k: v for k, v in shipped.meta.items() if k not in drop}
    for key, value in found.items():
        assert one.meta["csv_dialect"][key] == value, (name, key)


def test_missing_column_names_what_was_read(tmp_path):
    csv = tmp_path / "two.csv"
    csv.write_text(HEAD + "\n" + UNITS_ROW + "\n" + "\n".join(ROWS[:50]) + "\n")
    with pytest.raises(ArtefactError, match=r"two.csv: no column 'gyr_x' \(mapping .*m.yaml "
                       r"columns.gyro\); the CSV has n_samples.-, gyr_x.deg/s, .* \(read as: "
                       r"delimiter ',', 2 header row\(s\) at line\(s\) 1, 2, decimal '.'\)"):
        import_recording(csv, mapping(tmp_path, "m", sections_json=None, schedule=None,
                                      schedule_overrides={}, static_factor=None))


def test_a_row_longer_than_the_others_is_refused(tmp_path):
    csv = tmp_path / "long.csv"
    csv.write_text(HEAD + "\n" + "\n".join(ROWS[:20]) + "\n" + ROWS[20] + ",7\n")
    with pytest.raises(ArtefactError, match=r"long.csv: not a readable CSV \(line 22 has 8 "
                       r"fields, the rows before it 7"):
        import_recording(csv, mapping(tmp_path, "m", sections_json=None, schedule=None,
                                      schedule_overrides={}, static_factor=None))


def test_no_numbers_and_bad_dialect_keys(tmp_path):
    csv = tmp_path / "words.csv"
    csv.write_text("a,b,c\nd,e,f\n")
    with pytest.raises(ArtefactError, match="words.csv: no line of numbers among the first 2 "
                       "lines after the comments: set csv.header_rows"):
        import_recording(csv, mapping(tmp_path, "m"))
    with pytest.raises(ConfigError, match=r"csv.decimal ',' needs a delimiter other than ','"):
        import_recording(CSV, mapping(tmp_path, "d", csv={"delimiter": ",", "decimal": ","}))
    with pytest.raises(ConfigError, match=r"key 'csv.delimiter' is ':'; choose one of"):
        import_recording(CSV, mapping(tmp_path, "e", csv={"delimiter": ":"}))
    with pytest.raises(ConfigError, match=r"csv.name_row 2 is not one of the 2 header row"):
        import_recording(CSV, mapping(tmp_path, "f", csv={"header_rows": 2, "name_row": 2}))
    bad = tmp_path / "latin1.csv"
    bad.write_bytes(TEXT.encode()[:200] + b"\xe9\n")
    with pytest.raises(ArtefactError, match="latin1.csv: not a readable CSV \\(not UTF-8 text"):
        import_recording(bad, mapping(tmp_path, "g"))
