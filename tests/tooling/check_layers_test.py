"""The rules of scripts/check_layers.py, each on an include just allowed and
one just refused, and the whole check on a small tree."""
import os
import sys
import tempfile
import unittest

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "scripts"))
import check_layers  # noqa: E402


def why(includer, included, generated=False, system=False):
    return check_layers.violation(includer, included, generated, system)


class RulesTest(unittest.TestCase):
    def test_core_uses_pure_common_only(self):
        self.assertIsNone(why("services/obstacle/xh/pipeline.cpp",
                              "services/common/geometry/angles.h"))
        self.assertIn("pure common", why("services/obstacle/xh/pipeline.cpp",
                                         "services/common/dds/participant.h"))
        self.assertIn("pure common", why("services/obstacle/ukf/filter_csv.cpp",
                                         "services/common/program/command_line.h"))

    def test_option_loaders_may_read_the_configuration(self):
        self.assertIsNone(why("services/obstacle/xh/xh_options.cpp",
                              "services/common/config/dictionary.h"))
        self.assertIn("pure common", why("services/obstacle/xh/xh_options.cpp",
                                         "services/common/program/command_line.h"))

    def test_programs_and_their_command_lines_may_use_the_program_library(self):
        for name in ("calibrate_main.cpp", "filter_csv_command_line.cpp",
                     "filter_csv_command_line.h"):
            self.assertIsNone(why("services/obstacle/ukf/" + name,
                                  "services/common/program/command_line.h"), name)
        self.assertIn("pure common", why("services/obstacle/ukf/command_line_extra.cpp",
                                         "services/common/program/command_line.h"))

    def test_core_has_no_dds_yaml_or_generated_types(self):
        self.assertIn("no DDS", why("services/tilt/core/csv_source.cpp",
                                    "fastdds/dds/core/Entity.hpp", system=True))
        self.assertIn("no DDS", why("services/tilt/core/csv_source.cpp",
                                    "yaml-cpp/yaml.h", system=True))
        self.assertIsNone(why("services/tilt/core/csv_source.cpp", "Eigen/Core", system=True))
        self.assertIn("generated", why("services/tilt/core/csv_source.cpp",
                                       "ImuPubSubTypes.h", generated=True))
        self.assertIsNone(why("services/tilt/tilt_node.cpp", "ImuPubSubTypes.h",
                              generated=True))

    def test_one_service_never_includes_another(self):
        self.assertIsNone(why("services/obstacle/obstacle_node.cpp",
                              "services/obstacle/xh/pipeline.h"))
        self.assertIn("another", why("services/obstacle/obstacle_node.cpp",
                                     "services/tilt/core/tilt_sample.h"))
        self.assertIn("another", why("services/camera/stereo/camera_core_test.cpp",
                                     "services/obstacle/xh/pipeline.h"))

    def test_cores_never_include_their_node(self):
        self.assertIn("node", why("services/obstacle/xh/pipeline.cpp",
                                  "services/obstacle/obstacle_node.h"))

    def test_clients_use_common_not_services(self):
        self.assertIsNone(why("clients/grid_viewer/snapshots.cpp",
                              "services/common/pictures/pictures.h"))
        self.assertIn("client", why("clients/grid_viewer/snapshots.cpp",
                                    "services/obstacle/xh/pipeline.h"))
        self.assertIn("only clients", why("services/obstacle/obstacle_node.cpp",
                                          "clients/grid_viewer/snapshots.h"))

    def test_only_tests_use_the_test_support(self):
        self.assertIsNone(why("services/obstacle/xh/pipeline_test.cpp",
                              "services/common/testing/temp_dir.h"))
        self.assertIn("only tests", why("services/obstacle/xh/pipeline.cpp",
                                        "services/common/testing/temp_dir.h"))

    def test_pure_common_includes_no_edge_library(self):
        self.assertIsNone(why("services/common/grid/occupancy_grid.cpp",
                              "services/common/geometry/angles.h"))
        self.assertIn("edge", why("services/common/grid/occupancy_grid.cpp",
                                  "services/common/config/dictionary.h"))
        self.assertIn("service's code", why("services/common/service/diagnostics.cpp",
                                            "services/obstacle/xh/pipeline.h"))

    def test_top_level_tests_may_include_anything(self):
        self.assertIsNone(why("tests/services/service_probe.cpp",
                              "services/obstacle/xh/pipeline.h"))


class TreeTest(unittest.TestCase):
    def test_a_violation_in_a_tree_is_found_with_its_line(self):
        with tempfile.TemporaryDirectory() as root:
            def write(path, text):
                full = os.path.join(root, path)
                os.makedirs(os.path.dirname(full), exist_ok=True)
                with open(full, "w") as f:
                    f.write(text)
            write("services/common/dds/participant.h", "#pragma once\n")
            write("services/obstacle/xh/good.cpp", '#include <vector>\n')
            write("services/obstacle/xh/bad.cpp",
                  '#include <vector>\n#include "services/common/dds/participant.h"\n')
            problems = check_layers.check(root)
            self.assertEqual(len(problems), 1, problems)
            self.assertTrue(problems[0].startswith("services/obstacle/xh/bad.cpp:2: "),
                            problems[0])
            self.assertEqual(check_layers.main(["check_layers", root]), 1)
            os.remove(os.path.join(root, "services/obstacle/xh/bad.cpp"))
            self.assertEqual(check_layers.main(["check_layers", root]), 0)


if __name__ == "__main__":
    unittest.main()
