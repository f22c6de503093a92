"""The report's items: one module per figure or table.

:func:`sinscli.report.registry.discover_items` imports every module here (names starting
with ``_`` excepted); a module registers its item with
:func:`~sinscli.report.registry.figure` or :func:`~sinscli.report.registry.table`. Adding
a figure is adding a module — no list to update elsewhere.
"""
