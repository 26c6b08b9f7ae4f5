"""Exceptions of the layerlens package (the C++ library's typed errors arrive as these)."""


class InputError(ValueError):
    """Bad input: a file, field or argument that is not what was expected.

    ``file`` names the file ("" when the problem is an argument), ``field`` the header field,
    JSON key or argument ("dims", "bands[2].b1", "lenses[0].layer", ...).
    """

    def __init__(self, message: str, file: str = "", field: str = "") -> None:
        super().__init__(message)
        self.file = file
        self.field = field


class UnsupportedError(InputError):
    """Valid input that LayerLens does not handle (e.g. a DICOM transfer syntax without a codec)."""
