"""`ttb export twincat OUTDIR`: the PLC as a TwinCAT 3 project (and PLCopen XML).

    ttb export twincat out/                 write out/TtbBeltControl/... and the PLCopen file
    ttb export twincat out/ --check         then check it (shape, TC6 schema, blark, declarations)
    ttb export twincat out/ --links io-links.toml   add TcLinkTo attributes to the I/O GVL
    ttb export twincat out/ --force         replace files of the export that were changed since

Exporting again into the same folder keeps what XAE added to the project; see
tools/twincat/export.py and docs/twincat.md.

Exit code 0 when exported (and, with --check, every check passed).
"""
from __future__ import annotations

import argparse
from pathlib import Path

from tools.backends.configuration import MAIN_PROGRAM
from tools.twincat.export import DEFAULT_PROJECT, PROJECT_ROOT, export_twincat
from tools.twincat.gvl import load_links


def register(subparsers: argparse._SubParsersAction) -> None:
    parser = subparsers.add_parser("export", help="export the PLC for another tool (TwinCAT 3)")
    targets = parser.add_subparsers(dest="target", metavar="TARGET", required=True)
    twincat = targets.add_parser("twincat", help="write a TwinCAT 3 PLC project and a PLCopen XML file",
                                 description="Export plc/ as a TwinCAT 3.1 (build 4024 or later) PLC project: "
                                             "one .TcPOU per POU, one .TcDUT per type, GVLs for the I/O and "
                                             "constants, a task at the I/O definition's period (1 ms), a .plcproj, "
                                             "and a PLCopen XML file.")
    twincat.add_argument("outdir", type=Path, help="folder to write into (created if missing)")
    twincat.add_argument("--plc-dir", type=Path, default=None, help="PLC sources (default: plc/)")
    twincat.add_argument("--io", type=Path, default=None, help="I/O definition (default: PLC-DIR/io.toml)")
    twincat.add_argument("--name", default=DEFAULT_PROJECT, help=f"PLC project name (default: {DEFAULT_PROJECT})")
    twincat.add_argument("--program", default=MAIN_PROGRAM, help=f"program the task calls (default: {MAIN_PROGRAM})")
    twincat.add_argument("--links", type=Path, default=None,
                         help="TOML file with a [links] table: signal = \"TwinCAT I/O path\" (adds TcLinkTo)")
    twincat.add_argument("--force", action="store_true",
                         help="replace (or delete) files of the last export that were changed since, instead of "
                              "refusing")
    twincat.add_argument("--check", action="store_true",
                         help="check the result: XML shape, TC6 schema, blark parse, declarations")
    twincat.set_defaults(func=_export_twincat)


def _export_twincat(args: argparse.Namespace) -> int:
    links = load_links(args.links) if args.links else None
    result = export_twincat(args.outdir, plc_dir=args.plc_dir, io_definition=args.io, project=args.name,
                            program=args.program, links=links, force=args.force)
    print(f"{result.plcproj}: {result.pou_count} POUs, {result.dut_count} DUTs, {len(result.gvls)} GVLs, 1 task "
          f"({len(result.changed)} files changed, {len(result.removed)} of the last export removed)")
    for path in result.overwritten:
        print(f"replaced (--force), it was not as the last export left it: {path}")
    print(f"{result.plcopen}: PLCopen XML (tc6_0200)")
    libraries = ", ".join(result.libraries) or "none"
    print(f"TwinCAT libraries needed: {libraries}")
    if not args.check:
        return 0
    return _check(args, result)


def _check(args: argparse.Namespace, result) -> int:
    from sil.io import layout_image, load_io_definition
    from tools.twincat.cache import check_cache_dir
    from tools.backends.sources import plc_source_paths, read_sources
    from tools.twincat.schema import tc6_xsd_bytes
    from tools.twincat.verify import verify_export

    plc_dir = (args.plc_dir or PROJECT_ROOT / "plc").resolve()
    sources = read_sources(plc_source_paths(plc_dir), root=plc_dir.parent)
    layout = layout_image(load_io_definition(args.io or plc_dir / "io.toml"))
    cache = check_cache_dir()
    report = verify_export(result, sources, layout, tc6_xsd_bytes(cache / "tc6"), args.program,
                           cache_dir=cache / "blark")
    report.raise_if_failed()
    print(f"checked: {report.files} files well-formed and TwinCAT-shaped ({report.pous} POUs, {report.duts} DUTs, "
          f"{report.gvls} GVLs); PLCopen valid against TC6; blark parsed them into {report.parsed} objects whose "
          f"declarations ({report.variables_compared} variables) equal the sources'")
    return 0
