"""Deprecated alias for the files being rewritten: the attitude table's schema and
columns now live in :mod:`sinscli.integrators.attitude_table`; import from there."""

from sinscli.integrators.attitude_table import (ATTITUDE, COLUMN_GROUPS, DCM, ERR_ANGLE, ERRORS,
                                                REF_ERR_ANGLE, REF_ERRORS, attitude_columns,
                                                column_group, error_columns,
                                                initial_from_meta, initial_from_truth)

__all__ = ["ATTITUDE", "COLUMN_GROUPS", "DCM", "ERR_ANGLE", "ERRORS", "REF_ERR_ANGLE",
           "REF_ERRORS", "attitude_columns", "column_group", "error_columns",
           "initial_from_meta", "initial_from_truth"]
