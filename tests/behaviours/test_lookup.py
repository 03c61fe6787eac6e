import numpy as np

from skillgrade.behaviours.lookup import height_at
from skillgrade.world_model.profile import Profile


def test_height_at_is_the_profiles_own_to_the_bit():
    rng = np.random.default_rng(6)
    x = np.sort(rng.uniform(0.0, 0.85, 181))
    profile = Profile(x, 0.1 + 0.04 * rng.standard_normal(x.size))
    points = np.concatenate((rng.uniform(-0.1, 1.0, 3000), x, np.nextafter(x, 1.0), np.nextafter(x, -1.0)))
    for p in points.tolist():
        assert height_at(profile, p) == profile.height_at(p)
