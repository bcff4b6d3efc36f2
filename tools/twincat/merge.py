"""Merge the export's .plcproj into the one already there, keeping XAE's work.

The export owns some of a .plcproj: its properties (`tcfiles.OWNED_PROPERTIES`),
and the Compile, Folder and PlaceholderReference items of what it writes.
Everything else (items XAE added, other libraries, ProjectExtensions, other
PropertyGroups, comments) stays as it is, byte for byte: the merge edits the
text in place, at the positions a parser reports, rather than writing a
parsed tree back out (which would respell `<v></v>`, `xmlns=""` and the like).

- An owned property is set to the export's value; a property the export only
  seeds (ProgramVersion, ProjectVersion, ...) is added when missing and left
  as XAE keeps it otherwise; other properties are left alone.
- An item of the export is replaced in place; a missing one is inserted among
  the items of its kind, in the export's order (by path, ignoring case), or in
  an ItemGroup of its own after those of the kinds before it.
- An item the previous export owned (its manifest says so) that this export
  no longer writes is removed, with an ItemGroup that it leaves empty; but a
  Folder item stays while the project has an item inside the folder. Items
  nobody owned are never removed.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from xml.parsers import expat

from tools.twincat.errors import ExportError
from tools.twincat.tcfiles import ITEM_KINDS, OWNED_PROPERTIES, PlcProject, item_key, plcproj_items, \
    plcproj_properties, property_text

INDENT_ITEM = "    "
INDENT_GROUP = "  "


@dataclass
class _Node:
    tag: str  # the local name (the MSBuild namespace is the default one)
    attrs: dict[str, str]
    start: int  # byte offsets into the document: [start, end)
    open_end: int = 0  # the end of the start tag
    end: int = 0
    children: list["_Node"] = field(default_factory=list)
    comments: int = 0


def merge_plcproj(existing: str, project: PlcProject, owned_before: dict[str, list[str]]) -> str:
    """`existing` with the export's properties and items merged in.

    `owned_before` is kind -> [Include] of the items the previous export owned.
    """
    data = existing.encode("utf-8")
    root = _scan(data)
    edits: list[tuple[int, int, int, str]] = []  # (start, end, order, replacement)

    def edit(start: int, end: int, text: str) -> None:
        edits.append((start, end, len(edits), text))

    _merge_properties(data, root, project, edit)
    groups = [n for n in root.children if n.tag == "ItemGroup"]
    fresh = plcproj_items(project)
    removed: set[int] = set()  # id() of the items to remove
    filled: set[int] = set()  # id() of the groups that get new items
    anchor = _property_group(root)  # a new ItemGroup goes after the last group of an earlier kind
    staying: set[str] = set()  # keys of the Compile and Folder items the merged project has
    for kind in ITEM_KINDS:
        wanted = {item_key(include): text for include, text in fresh[kind]}
        old = {item_key(include) for include in owned_before.get(kind, [])}
        items = [(g, n) for g in groups for n in g.children if n.tag == kind]
        if kind == "Folder":  # XAE's folders stay, and so do the export's old ones holding anything that stays
            staying |= {item_key(n.attrs.get("Include", "")) for _, n in items} - old
        for _, node in items:
            key = item_key(node.attrs.get("Include", ""))
            if key in wanted:
                edit(node.start, node.end, wanted.pop(key))
            elif key in old and not (kind == "Folder" and _holds(key, staying)):
                removed.add(id(node))
        staying |= {item_key(n.attrs.get("Include", "")) for _, n in items if id(n) not in removed}
        staying |= {item_key(include) for include, _ in fresh[kind]}
        missing = [(key, text) for key, text in ((item_key(i), t) for i, t in fresh[kind]) if key in wanted]
        if missing and items:
            home = items[0][0]  # the first group holding items of this kind
            in_home = [n for g, n in items if g is home]
            kept = [n for n in in_home if id(n) not in removed]
            indent = _indent(data, in_home[-1]) or INDENT_ITEM
            for key, text in missing:
                after = next((n for n in kept if item_key(n.attrs.get("Include", "")) > key), None)
                if after is not None:
                    edit(after.start, after.start, f"{text}\n{indent}")
                else:
                    edit(in_home[-1].end, in_home[-1].end, f"\n{indent}{text}")
            filled.add(id(home))
        elif missing:
            lines = [f"{INDENT_GROUP}<ItemGroup>"] + [f"{INDENT_ITEM}{t}" for _, t in missing]
            at = anchor.end if anchor is not None else root.open_end
            edit(at, at, "\n" + "\n".join(lines + [f"{INDENT_GROUP}</ItemGroup>"]))
        anchor = next((g for g in reversed(groups) if any(n.tag == kind for n in g.children)), anchor)
    for group in groups:
        gone = [n for n in group.children if id(n) in removed]
        if gone and len(gone) == len(group.children) and not group.comments and id(group) not in filled:
            edit(*_line_span(data, group), "")  # emptied: the group goes too
        else:
            for node in gone:
                edit(*_line_span(data, node), "")
    return _apply(data, edits).decode("utf-8")


def _holds(folder: str, keys: set[str]) -> bool:
    return any(key.startswith(folder + "/") for key in keys)


def _merge_properties(data: bytes, root: _Node, project: PlcProject, edit) -> None:
    group = _property_group(root)
    properties = plcproj_properties(project)
    if group is None:
        lines = [f"{INDENT_GROUP}<PropertyGroup>"] + [f"{INDENT_ITEM}{property_text(n, v)}" for n, v in properties]
        edit(root.open_end, root.open_end, "\n" + "\n".join(lines + [f"{INDENT_GROUP}</PropertyGroup>"]))
        return
    present = {}
    for node in group.children:
        present.setdefault(node.tag, node)
    indent = next((_indent(data, n) for n in group.children if _indent(data, n)), INDENT_ITEM)
    after = group.open_end
    for name, value in properties:
        node = present.get(name)
        if node is not None:
            if name in OWNED_PROPERTIES:
                edit(node.start, node.end, property_text(name, value))
            after = node.end
        else:
            edit(after, after, f"\n{indent}{property_text(name, value)}")


def _property_group(root: _Node) -> _Node | None:
    """The project's own PropertyGroup: the first one without a Condition."""
    return next((n for n in root.children if n.tag == "PropertyGroup" and "Condition" not in n.attrs), None)


def _scan(data: bytes) -> _Node:
    """The elements of the document down to depth 2, with their byte offsets."""
    parser = expat.ParserCreate()
    stack: list[_Node] = []
    found: list[_Node] = []

    def start(name: str, attrs: dict[str, str]) -> None:
        node = _Node(name.rsplit(":", 1)[-1], attrs, parser.CurrentByteIndex)
        node.open_end = _start_tag_end(data, node.start)
        if len(stack) <= 2 and stack:
            stack[-1].children.append(node)
        if not stack:
            found.append(node)
        stack.append(node)

    def end(_name: str) -> None:
        node = stack.pop()
        at = parser.CurrentByteIndex
        node.end = data.index(b">", at) + 1 if data.startswith(b"</", at) else at

    def comment(_text: str) -> None:
        if stack:
            stack[-1].comments += 1

    parser.StartElementHandler = start
    parser.EndElementHandler = end
    parser.CommentHandler = comment
    try:
        parser.Parse(data, True)
    except expat.ExpatError as exc:
        raise ExportError(f"the .plcproj already there is not well-formed XML ({exc}); it cannot be merged") from exc
    root = found[0]
    if root.tag != "Project":
        raise ExportError(f"the .plcproj already there has a <{root.tag}> root, not an MSBuild <Project>")
    return root


def _start_tag_end(data: bytes, start: int) -> int:
    """The offset after the '>' closing the start tag at `start` (quotes may hold '>')."""
    quote = None
    for i in range(start, len(data)):
        c = data[i:i + 1]
        if quote:
            if c == quote:
                quote = None
        elif c in (b'"', b"'"):
            quote = c
        elif c == b">":
            return i + 1
    raise ExportError("the .plcproj already there ends inside a tag")


def _indent(data: bytes, node: _Node) -> str:
    """The whitespace before `node` on its line ('' if something else precedes it)."""
    line = data.rfind(b"\n", 0, node.start) + 1
    prefix = data[line:node.start]
    return prefix.decode() if prefix.strip() == b"" else ""


def _line_span(data: bytes, node: _Node) -> tuple[int, int]:
    """`node` with the line end and indentation before it (what removing its lines removes)."""
    start = node.start
    while start > 0 and data[start - 1:start] in (b" ", b"\t"):
        start -= 1
    if start > 0 and data[start - 1:start] == b"\n":
        start -= 1
    return start, node.end


def _apply(data: bytes, edits: list[tuple[int, int, int, str]]) -> bytes:
    out = []
    at = 0
    for start, end, _, text in sorted(edits):
        if start < at:
            raise AssertionError("overlapping edits of the .plcproj")  # a bug here, not in the file
        out += [data[at:start], text.encode("utf-8")]
        at = end
    out.append(data[at:])
    return b"".join(out)
