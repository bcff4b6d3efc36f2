"""TwinCAT 3 file texts: .TcPOU, .TcDUT, .TcGVL, .TcTTO and .plcproj.

The shapes follow what TwinCAT XAE (3.1.4024) writes and public projects
keep under version control (tcunit/TcUnit, pcdshub/lcls-twincat-general):
a `TcPlcObject Version="1.1.0.1"` root, one object per file named like the
object, ST in CDATA sections, declaration and implementation apart, and an
MSBuild `.plcproj` that lists every file. As XAE saves them: two-space XML
indentation, no line end after the closing root tag, and no ProductVersion
on the objects (XAE writes one only when the project's WriteProductVersion
is true; the .plcproj says false and keeps the version in ProgramVersion).
Text is written with `\\n`; `write_text_file` stores it as TwinCAT does on
Windows (UTF-8 with BOM, CRLF).
"""
from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path, PurePosixPath, PureWindowsPath
from xml.sax.saxutils import escape, quoteattr

from tools.twincat.guids import braced, stable_guid

TC_PLC_OBJECT_VERSION = "1.1.0.1"
# The oldest TwinCAT build the export targets (the .plcproj's ProgramVersion).
PRODUCT_VERSION = "3.1.4024.12"
MSBUILD_NAMESPACE = "http://schemas.microsoft.com/developer/msbuild/2003"
TASK_NAME = "PlcTask"
TASK_PRIORITY = 20  # XAE's default for the first PLC task
US_PER_MS = 1000


def cdata(text: str) -> str:
    """A CDATA section holding text exactly (a ']]>' inside is split across two sections)."""
    return "<![CDATA[" + text.replace("]]>", "]]]]><![CDATA[>") + "]]>"


def _header() -> str:
    return ('<?xml version="1.0" encoding="utf-8"?>\n'
            f'<TcPlcObject Version="{TC_PLC_OBJECT_VERSION}">\n')


def tcpou_text(project: str, name: str, declaration: str, body: str) -> str:
    """A POU (FUNCTION, FUNCTION_BLOCK or PROGRAM) in structured text."""
    guid = braced(stable_guid(project, "POU", name))
    return (_header()
            + f'  <POU Name={quoteattr(name)} Id="{guid}" SpecialFunc="None">\n'
            + f"    <Declaration>{cdata(declaration)}</Declaration>\n"
            + "    <Implementation>\n"
            + f"      <ST>{cdata(body)}</ST>\n"
            + "    </Implementation>\n"
            + "  </POU>\n"
            + "</TcPlcObject>")


def tcdut_text(project: str, name: str, declaration: str) -> str:
    guid = braced(stable_guid(project, "DUT", name))
    return (_header()
            + f'  <DUT Name={quoteattr(name)} Id="{guid}">\n'
            + f"    <Declaration>{cdata(declaration)}</Declaration>\n"
            + "  </DUT>\n"
            + "</TcPlcObject>")


def tcgvl_text(project: str, name: str, declaration: str) -> str:
    guid = braced(stable_guid(project, "GVL", name))
    return (_header()
            + f'  <GVL Name={quoteattr(name)} Id="{guid}">\n'
            + f"    <Declaration>{cdata(declaration)}</Declaration>\n"
            + "  </GVL>\n"
            + "</TcPlcObject>")


def tctto_text(project: str, program: str, period_ms: int, task: str = TASK_NAME,
               priority: int = TASK_PRIORITY) -> str:
    """A cyclic task calling `program` every `period_ms` (TwinCAT counts in microseconds)."""
    def guid(role: str) -> str:
        return braced(stable_guid(project, f"TASK.{role}", task))

    return (_header()
            + f'  <Task Name={quoteattr(task)} Id="{guid("ID")}">\n'
            + "    <!--CycleTime in micro seconds.-->\n"
            + f"    <CycleTime>{period_ms * US_PER_MS}</CycleTime>\n"
            + f"    <Priority>{priority}</Priority>\n"
            + "    <PouCall>\n"
            + f"      <Name>{escape(program)}</Name>\n"
            + "    </PouCall>\n"
            + f"    <TaskFBGuid>{guid('TASKFB')}</TaskFBGuid>\n"
            + f"    <Fb_init>{guid('FB_INIT')}</Fb_init>\n"
            + f"    <Fb_exit>{guid('FB_EXIT')}</Fb_exit>\n"
            + f"    <CycleUpdate>{guid('CYCLEUPDATE')}</CycleUpdate>\n"
            + f"    <PostCycleUpdate>{guid('POSTCYCLEUPDATE')}</PostCycleUpdate>\n"
            + "  </Task>\n"
            + "</TcPlcObject>")


@dataclass(frozen=True)
class LibraryReference:
    """A TwinCAT library the project needs, as a placeholder resolved to its newest version."""

    name: str
    company: str = "Beckhoff Automation GmbH"


@dataclass
class PlcProject:
    """What the .plcproj lists."""

    name: str
    title: str
    description: str
    files: list[PurePosixPath] = field(default_factory=list)  # relative to the project folder
    link_always: set[PurePosixPath] = field(default_factory=set)
    libraries: list[LibraryReference] = field(default_factory=list)


# Properties the export sets on every export (derived from the project's name and text).
OWNED_PROPERTIES = ("ProjectGuid", "Name", "Application", "TypeSystem", "Implicit_Task_Info", "Implicit_KindOfTask",
                    "Implicit_Jitter_Distribution", "LibraryReferences", "Title", "Description")
# Item kinds the export writes, in the order of their ItemGroups.
ITEM_KINDS = ("Compile", "Folder", "PlaceholderReference")


def plcproj_properties(project: PlcProject) -> list[tuple[str, str]]:
    """The first PropertyGroup, in XAE's order: the owned ones, and defaults a first save has."""
    def guid(role: str) -> str:
        return braced(stable_guid(project.name, "PLCPROJ", role))

    return [
        ("FileVersion", "1.0.0.0"),
        ("SchemaVersion", "2.0"),
        ("ProjectGuid", guid("PROJECT")),
        ("SubObjectsSortedByName", "True"),
        ("Name", project.name),
        ("ProgramVersion", PRODUCT_VERSION),
        ("Application", guid("APPLICATION")),
        ("TypeSystem", guid("TYPESYSTEM")),
        ("Implicit_Task_Info", guid("IMPLICIT_TASK_INFO")),
        ("Implicit_KindOfTask", guid("IMPLICIT_KINDOFTASK")),
        ("Implicit_Jitter_Distribution", guid("IMPLICIT_JITTER_DISTRIBUTION")),
        ("LibraryReferences", guid("LIBRARYREFERENCES")),
        ("CombineIds", "false"),
        ("Released", "false"),
        ("Title", project.title),
        ("Description", project.description),
        ("ProjectVersion", "0.0.0.0"),
        ("WriteProductVersion", "false"),
    ]


def property_text(name: str, value: str) -> str:
    return f"<{name}>{escape(value)}</{name}>"


def plcproj_items(project: PlcProject) -> dict[str, list[tuple[str, str]]]:
    """Kind -> [(Include, element text)] in the order written; an element's
    first line has no indentation, its inner lines the one of an item."""
    files = sorted(project.files, key=item_key)
    folders = sorted({parent for f in files for parent in f.parents if str(parent) != "."}, key=item_key)
    compile_items = []
    for path in files:
        lines = [f"<Compile Include={quoteattr(windows_path(path))}>", "      <SubType>Code</SubType>"]
        if path in project.link_always:
            lines.append("      <LinkAlways>true</LinkAlways>")
        lines.append("    </Compile>")
        compile_items.append((windows_path(path), "\n".join(lines)))
    folder_items = [(windows_path(f), f"<Folder Include={quoteattr(windows_path(f))} />") for f in folders]
    library_items = []
    for library in project.libraries:
        resolution = f"{escape(library.name)}, * ({escape(library.company)})"
        library_items.append((library.name, "\n".join([
            f"<PlaceholderReference Include={quoteattr(library.name)}>",
            f"      <DefaultResolution>{resolution}</DefaultResolution>",
            f"      <Namespace>{escape(library.name)}</Namespace>",
            "    </PlaceholderReference>"])))
    return {"Compile": compile_items, "Folder": folder_items, "PlaceholderReference": library_items}


def item_key(include: str | PurePosixPath) -> str:
    """How items are sorted and matched: by path, ignoring case (as Windows does)."""
    return str(include).replace("\\", "/").upper()


def plcproj_text(project: PlcProject) -> str:
    """The MSBuild project of the PLC: properties, every file, its folders, its libraries."""
    out = [
        '<?xml version="1.0" encoding="utf-8"?>',
        f'<Project DefaultTargets="Build" xmlns="{MSBUILD_NAMESPACE}">',
        "  <PropertyGroup>",
    ]
    out += [f"    {property_text(name, value)}" for name, value in plcproj_properties(project)]
    out.append("  </PropertyGroup>")
    for kind, items in plcproj_items(project).items():
        if items or kind == "Compile":
            out.append("  <ItemGroup>")
            out += [f"    {text}" for _, text in items]
            out.append("  </ItemGroup>")
    out.append("</Project>")
    return "\n".join(out)


def windows_path(path: PurePosixPath) -> str:
    """MSBuild spells paths with backslashes on every platform."""
    return str(PureWindowsPath(*path.parts))


def file_bytes(text: str) -> bytes:
    """The bytes XAE stores for a text: UTF-8 with BOM, CRLF (the same on Windows and POSIX)."""
    return b"\xef\xbb\xbf" + text.replace("\r\n", "\n").replace("\n", "\r\n").encode("utf-8")


def file_text(data: bytes) -> str:
    """The text of a file as `file_bytes` stores it (BOM dropped, CRLF read as \\n)."""
    return data.decode("utf-8-sig").replace("\r\n", "\n")


def write_text_file(path: Path, text: str) -> bool:
    """Store text as XAE does (UTF-8 with BOM, CRLF); returns True when the file changed."""
    data = file_bytes(text)
    path.parent.mkdir(parents=True, exist_ok=True)
    if path.is_file() and path.read_bytes() == data:
        return False
    path.write_bytes(data)
    return True
