"""Command line: ``rollnoise verify ARCHIVE``."""

from __future__ import annotations

import argparse
import sys

from rollnoise import __version__


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="rollnoise", description=__doc__)
    parser.add_argument("--version", action="version", version=f"rollnoise {__version__}")
    sub = parser.add_subparsers(dest="command", required=True)
    verify = sub.add_parser("verify", help="check an archive's manifest and datasets")
    verify.add_argument("archive", nargs="+")
    args = parser.parse_args(argv)

    if args.command == "verify":
        from rollnoise.archive import verify_archive

        failed = False
        for path in args.archive:
            problems = verify_archive(path)
            for p in problems:
                print(f"FAIL {p}", file=sys.stderr)
            if problems:
                failed = True
            else:
                print(f"OK   {path}")
        return 1 if failed else 0
    return 2


if __name__ == "__main__":
    sys.exit(main())
