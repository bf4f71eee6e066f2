"""xhmap_testing.nav2 against the rules of Nav2's static layer: what each
cell value becomes with the default parameters and with others."""
import unittest

from xhmap_testing import nav2
from xhmap_testing.nav2 import (FREE_SPACE, INSCRIBED_INFLATED_OBSTACLE, LETHAL_OBSTACLE,
                                NO_INFORMATION, StaticLayerParameters, interpret_value)


class Nav2StaticLayerTest(unittest.TestCase):
    def test_defaults_are_trinary_with_lethal_at_100(self):
        self.assertEqual(interpret_value(100), LETHAL_OBSTACLE)
        self.assertEqual(interpret_value(99), INSCRIBED_INFLATED_OBSTACLE)
        self.assertEqual(interpret_value(98), FREE_SPACE)
        self.assertEqual(interpret_value(65), FREE_SPACE, "a graded 65 is free to Nav2")
        self.assertEqual(interpret_value(0), FREE_SPACE)
        self.assertEqual(interpret_value(-1), FREE_SPACE, "unknown is free without tracking")

    def test_unknown_tracked(self):
        p = StaticLayerParameters(track_unknown_space=True)
        self.assertEqual(interpret_value(-1, p), NO_INFORMATION)
        self.assertEqual(interpret_value(0, p), FREE_SPACE)

    def test_graded_when_not_trinary(self):
        p = StaticLayerParameters(trinary_costmap=False, lethal_cost_threshold=65)
        self.assertEqual(interpret_value(65, p), LETHAL_OBSTACLE)
        self.assertEqual(interpret_value(64, p), int(64 / 65 * LETHAL_OBSTACLE))
        self.assertEqual(interpret_value(0, p), FREE_SPACE)

    def test_threshold_is_clamped_to_100(self):
        p = StaticLayerParameters(lethal_cost_threshold=150)
        self.assertEqual(interpret_value(100, p), LETHAL_OBSTACLE)
        self.assertEqual(nav2.DEFAULTS.lethal_cost_threshold, 100)


if __name__ == "__main__":
    unittest.main()
