"""User-facing errors: one line that names the file, the key and the fix."""


class InputError(Exception):
    """A mistake in an input file (scene, materials, pipeline configuration).

    str() is the single line shown to the user: ``FILE: KEY: PROBLEM; fix: FIX``.
    """

    def __init__(self, path, key: str, problem: str, fix: str = ""):
        self.path = str(path)
        self.key = key or "(top level)"
        self.problem = problem
        self.fix = fix
        line = f"{self.path}: {self.key}: {problem}"
        if fix:
            line += f"; fix: {fix}"
        super().__init__(line)


class EngineError(RuntimeError):
    """A simulation engine failed; the message carries the engine's own error text."""


class RunError(RuntimeError):
    """A run went wrong physically (NaN, bodies passing each other, energy not conserved):
    its result cannot be trusted. The message names the scene, the time and the contact."""
