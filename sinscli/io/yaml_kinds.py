"""What a YAML file is, told from its keys, so that a file given in the wrong place is
refused as such ("this is a calibration file, expected an import mapping") rather than by
the first key the expected kind does not know.

Artefacts written by sinscli say what they are (``kind:``); configs do not, and are told by
keys only their kind has (checked in :data:`CONFIG_KINDS` order, the most specific first).
:func:`refuse_wrong_kind` is called by the readers only once a file has failed to read as
what they expected: a valid file is never second-guessed.
"""

from __future__ import annotations

from sinscli.errors import ConfigError

#: artefact ``kind`` -> what it is, for messages
ARTEFACT_KINDS: dict[str, str] = {
    "calibration": "a calibration file (kind: calibration, written by sinscli calibrate)",
    "alignment": "an alignment file (kind: alignment, written by sinscli align)",
    "noise_terms": "a noise-terms file (kind: noise_terms, written by sinscli noise)",
    "coning_fits": "a coning-fits file (kind: coning_fits, written by sinscli sweep-coning)",
    "calibration_study": "a calibration study summary (kind: calibration_study, written by "
                         "sinscli calibrate --study)",
    "alignment_study": "an alignment study summary (kind: alignment_study, written by "
                       "sinscli align --study)",
    "advise": "an advice (kind: advise, written by sinscli advise)",
    "advise_costs": "a cost table (kind: advise_costs, written by make bench)",
}

#: config kind -> (what it is, keys any one of which tells it), most specific first
CONFIG_KINDS: dict[str, tuple[str, tuple[str, ...]]] = {
    "mapping": ("an import mapping (sinscli import --map)",
                ("columns", "files", "gyro_unit", "accel_unit", "time_unit")),
    "environment": ("an advise environment (sinscli advise -e)",
                    ("components", "psd", "budget_deg_h")),
    "motion": ("a motion config (sinscli simulate motion -c)", ("motion",)),
    "stand": ("a stand-session config (sinscli simulate stand -c)", ("segments",)),
    "alignment_study_config": ("an alignment study config (sinscli align --study -c)",
                        ("windows_s", "tilt_sigma_deg", "classes")),
    "study": ("a calibration study config (sinscli calibrate --study -c)",
              ("runs", "triad", "reference")),
    "schedule": ("a calibration schedule (sinscli simulate calibration -c, mapping "
                 "schedule:)", ("positions", "poses", "triads", "transition_s")),
    "sweep": ("a coning-sweep config (sinscli sweep-coning -c)", ("mu", "periods")),
    "noise": ("a noise config (sinscli noise -c)",
              ("per_octave", "fit_max_fraction", "fit_min_tau_s", "tau_max_s", "resolution",
               "terms")),
    "alignment_config": ("an alignment config (sinscli align -c)",
                  ("detector", "gyrocompass", "heading")),
}

#: config class name (sinscli.config.load_config's ``cls``) -> config kind
CLASS_KINDS = {"SimulationConfig": "motion", "StandSessionConfig": "stand",
               "AlignmentStudyConfig": "alignment_study_config", "StudyConfig": "study",
               "ScheduleSpec": "schedule", "SweepConfig": "sweep", "NoiseConfig": "noise",
               "AlignmentConfig": "alignment_config", "Mapping": "mapping"}


def recognise(doc) -> tuple[str, str] | None:
    """(kind, what it is) of a parsed YAML document, or None if nothing tells."""
    if not isinstance(doc, dict):
        return None
    kind = doc.get("kind")
    if isinstance(kind, str):
        return kind, ARTEFACT_KINDS.get(kind, f"a sinscli artefact of kind {kind!r}")
    for name, (what, keys) in CONFIG_KINDS.items():
        if any(k in doc for k in keys):
            return name, what
    return None


def describe(kind: str) -> str:
    """What a file of ``kind`` (artefact or config kind) is, for messages."""
    if kind in ARTEFACT_KINDS:
        return ARTEFACT_KINDS[kind]
    if kind in CONFIG_KINDS:
        return CONFIG_KINDS[kind][0]
    return f"a {kind} file"


def refuse_wrong_kind(path, doc, expected: str, error=ConfigError) -> None:
    """Raise ``error`` saying what the file is and what was expected, when ``doc`` is
    recognised as another kind than ``expected``; return otherwise."""
    found = recognise(doc)
    if found is None or found[0] == expected:
        return
    raise error(f"{path}: this is {found[1]}, expected {describe(expected)}")
