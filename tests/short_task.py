"""The short simulated task the end-to-end tests run: a 12 cm flat profile in S2, 1.2 cm under an
offset surface, a grading skill with its defaults."""


def short_task(max_iterations: int, plots: bool | None = None) -> str:
    """The task file's text, stopping after ``max_iterations``; ``plots`` sets ``output.plots``
    (None: the default)."""
    text = f"""\
name: short
seed: 5
material: {{preset: S2}}
desired: {{kind: flat, x_range: [30 cm, 42 cm], height: 10 cm}}
initial: {{kind: offset, pe: 1.2 cm}}
skills: [{{grading: {{}}}}]
termination: {{max_iterations: {max_iterations}}}
"""
    return text if plots is None else text + f"output: {{plots: {str(plots).lower()}}}\n"
