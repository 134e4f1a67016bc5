"""Errors meant for users: one sentence naming the file, key or value and the fix.

The CLI prints a `UserError` without a traceback and exits with status 2. Anything else is a
programming error and keeps its traceback.
"""

from __future__ import annotations


class UserError(Exception):
    """A problem with the user's input (a file, a flag, a name), not with sdx itself."""


class PluginError(UserError):
    """A plugin could not be found or loaded."""


class ConfigError(UserError):
    """A config or model file is malformed; the message names the file and the key."""
