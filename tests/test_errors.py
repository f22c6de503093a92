"""Structured errors: what is at fault travels as fields, and each caller words it — the
command line by its flags, a Python caller by the keywords."""

from sinscli.cli.main import flag_of
from sinscli.errors import SinsError, UsageError


def test_fields_render_as_one_line_in_the_callers_words():
    e = SinsError("lies outside the record (time stamps 0 to 10 s)", option="bias_window",
                  value=(10.0, 20.0), file="st.parquet")
    assert (e.option, e.value, e.file) == ("bias_window", (10.0, 20.0), "st.parquet")
    assert str(e) == "st.parquet: bias_window 10:20 s: lies outside the record (time stamps 0 to 10 s)"
    assert e.render(flag_of) == ("st.parquet: --bias-window 10:20 s: lies outside the record "
                                 "(time stamps 0 to 10 s)")


def test_other_parameters_named_in_the_message_follow_the_caller():
    e = UsageError("give <<section>> or <<window>>, not both", option="window")
    assert str(e) == "window: give section or window, not both"
    assert e.render(flag_of) == "--window: give --section or --window, not both"
    # flags that are not the name with '_' -> '-'
    assert flag_of("coning_window_s") == "--coning-window" and flag_of("method") == "-m/--method"


def test_a_file_is_added_once_by_the_caller_that_knows_it():
    e = SinsError("the record has 1 sample(s): nothing to integrate")
    assert e.located("a.parquet") is e and e.file == "a.parquet"
    e.located("b.parquet")                           # the first one stays
    assert str(e) == "a.parquet: the record has 1 sample(s): nothing to integrate"
    # a message that starts with its file is not prefixed twice
    assert str(SinsError("a.parquet: damaged", file="a.parquet")) == "a.parquet: damaged"
