"""Retarget (issue 16): where the declared material cannot hold the desired profile, grade to what it holds."""
