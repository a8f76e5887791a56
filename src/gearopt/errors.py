"""User-facing input errors: one line that names the field and the allowed values."""


class InputError(ValueError):
    """Bad user input (campaign, design or operating point); ``str()`` is one line."""
