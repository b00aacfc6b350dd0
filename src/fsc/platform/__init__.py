"""Platform profiles (SPEC section 5): the robot's typed fields, constants, functions and
actions, and how to generate and build code for it. Built-in profiles live in ``profiles/``."""

from fsc.conditions.functions import BUILTIN_FUNCTIONS, FunctionDecl
from fsc.platform.profile import (
    ActionDecl,
    ConstantDecl,
    Field,
    Profile,
    ProfileError,
    builtin_profile_names,
    load_profile,
    parse_profile,
    read_profile,
)

__all__ = [
    "BUILTIN_FUNCTIONS", "ActionDecl", "ConstantDecl", "Field", "FunctionDecl", "Profile",
    "ProfileError", "builtin_profile_names", "load_profile", "parse_profile", "read_profile",
]
