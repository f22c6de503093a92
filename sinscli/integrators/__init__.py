"""Attitude integration: the method families behind one interface and one registry."""

from sinscli.integrators.integrate import AttitudeHistory, integrate, windows
from sinscli.integrators.method import Method, SecondOrderForm
from sinscli.integrators.registry import REGISTRY, equations, get_method, load_methods, method_names

load_methods()

__all__ = ["AttitudeHistory", "integrate", "windows", "REGISTRY", "Method", "SecondOrderForm",
           "equations", "get_method", "load_methods", "method_names"]
