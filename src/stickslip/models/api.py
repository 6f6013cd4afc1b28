"""Everything a model author needs, in one public module (no private import).

A model is one module (the contract: :mod:`stickslip.models.base`). Its compiled kernel uses the
contact kinds and modes, and the friction laws' compiled block; its declaration a :class:`Model`
registered with :func:`register`, a frozen record validated with :func:`check` and
:func:`positive`, and the config sections every model shares (:data:`COMMON`). E.g.
``tests/core/test_model_interface.py`` (a 1-DOF model written in a test file) imports only from here::

    from stickslip.models.api import (COMMON, FRICTION, NF, STUCK, Model, Variable, dynamic_torque,
                                      pack_friction, positive, register, static_torque)
"""

from __future__ import annotations

from .._kernel.build import specialise
from .._kernel.codes import AUTO, FRICTION, GAP, IN_CONTACT, LIFTED, SLIP_NEG, SLIP_POS, STUCK
from .._kernel.friction import NF, contact_torque, curvature_bound, dynamic_torque, pack_friction, static_torque
from ..config import COMMON
from ..params import Coulomb, Pavone, Table, Tube, check, check_friction, first_bad, positive, shear_modulus
from . import get, names, register
from .base import Model, Variable

__all__ = [
    # the declaration
    "Model", "Variable", "register", "get", "names", "COMMON",
    # the record
    "check", "first_bad", "positive", "check_friction", "Coulomb", "Pavone", "Table", "Tube", "shear_modulus",
    # the compiled kernel: contacts and their modes
    "FRICTION", "GAP", "STUCK", "SLIP_POS", "SLIP_NEG", "IN_CONTACT", "LIFTED", "AUTO",
    # the compiled kernel: friction laws (a block of NF entries of P at the model's offset)
    "NF", "dynamic_torque", "static_torque", "contact_torque", "curvature_bound", "pack_friction",
    # variants compiled from one source
    "specialise",
]
