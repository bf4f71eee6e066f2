"""The command lines of the stand-alone test programs: --help prints the
program's docstring as written, and the programs that start the services of
a build folder take the same three options for it."""
import argparse


def program_parser(doc):
    """An ArgumentParser whose --help prints 'doc' (the program's docstring)
    with its line breaks kept."""
    return argparse.ArgumentParser(description=doc,
                                   formatter_class=argparse.RawDescriptionHelpFormatter)


def services_parser(doc):
    """program_parser(doc) with the required --bin (the build folder),
    --config (the folder of the test configuration files) and --profiles
    (the Fast DDS XML profiles file)."""
    parser = program_parser(doc)
    parser.add_argument("--bin", required=True, help="the build folder")
    parser.add_argument("--config", required=True,
                        help="the folder of the test configurations (tests/services)")
    parser.add_argument("--profiles", required=True, help="the Fast DDS XML profiles file")
    return parser
