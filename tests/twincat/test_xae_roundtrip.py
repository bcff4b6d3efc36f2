"""Exporting again into a project XAE has worked on: the manifest, the merged
.plcproj, and files changed since the last export."""
from __future__ import annotations

import json
from pathlib import Path, PurePosixPath

import pytest

from tools.twincat import ExportError, export_twincat, tcfiles
from tools.twincat.manifest import MANIFEST_NAME, digest
from tools.twincat.merge import merge_plcproj
from tools.twincat.roundtrip import plcproj_files

# A POU as XAE saves one: BOM, CRLF, two-space indentation, no ProductVersion, no line end at the end.
XAE_POU = (
    '<?xml version="1.0" encoding="utf-8"?>\n'
    '<TcPlcObject Version="1.1.0.1">\n'
    '  <POU Name="FB_Helper" Id="{3f6c2a51-0d4e-4b8a-9c1f-7e2d5a6b8c90}" SpecialFunc="None">\n'
    '    <Declaration><![CDATA[FUNCTION_BLOCK FB_Helper\n'
    'VAR_INPUT\n'
    '\tbEnable : BOOL;\n'
    'END_VAR\n'
    'VAR\n'
    '\tfbTimer : TON;\n'
    'END_VAR]]></Declaration>\n'
    '    <Implementation>\n'
    '      <ST><![CDATA[fbTimer(IN := bEnable, PT := T#1S);]]></ST>\n'
    '    </Implementation>\n'
    '  </POU>\n'
    '</TcPlcObject>')
XAE_COMPILE = ('    <Compile Include="POUs\\Helpers\\FB_Helper.TcPOU">\n'
               '      <SubType>Code</SubType>\n'
               '    </Compile>\n')
XAE_FOLDER = '    <Folder Include="POUs\\Helpers" />\n'
# What XAE adds after "Add library": a placeholder next to the export's Tc2_Standard, a
# fixed-version library in a group of its own, and the project's options.
XAE_PLACEHOLDER = (
    '    <PlaceholderReference Include="Tc3_Module">\n'
    '      <DefaultResolution>Tc3_Module, * (Beckhoff Automation GmbH)</DefaultResolution>\n'
    '      <Namespace>Tc3_Module</Namespace>\n'
    '    </PlaceholderReference>\n')
XAE_TAIL = (
    '  <ItemGroup>\n'
    '    <LibraryReference Include="Tc3_JsonXml, 3.3.7.0 (Beckhoff Automation GmbH)">\n'
    '      <Namespace>Tc3_JsonXml</Namespace>\n'
    '    </LibraryReference>\n'
    '  </ItemGroup>\n'
    '  <ProjectExtensions>\n'
    '    <PlcProjectOptions>\n'
    '      <XmlArchive>\n'
    '        <Data>\n'
    '          <o xml:space="preserve" t="OptionKey">\n'
    '      <v n="Name">"&lt;ProjectRoot&gt;"</v>\n'
    '      <d n="Values" t="Hashtable" ckt="String" cvt="String">\n'
    '        <v>ActiveVisuProfile</v>\n'
    '        <v></v>\n'
    '      </d>\n'
    '    </o>\n'
    '        </Data>\n'
    '      </XmlArchive>\n'
    '    </PlcProjectOptions>\n'
    '  </ProjectExtensions>\n')

# A POU more in the sources (plc/ already needs Tc2_Standard for R_TRIG).
EDGE_FB = """FUNCTION_BLOCK FB_EdgeCount
VAR_INPUT
  Signal : BOOL; (* input [-] *)
END_VAR
VAR_OUTPUT
  Count : DINT; (* rising edges seen [-] *)
END_VAR
VAR
  Edge : R_TRIG;
END_VAR
Edge(CLK := Signal);
IF Edge.Q THEN
  Count := Count + 1;
END_IF;
END_FUNCTION_BLOCK
"""


def _tree(folder: Path) -> dict[str, bytes]:
    return {p.relative_to(folder).as_posix(): p.read_bytes() for p in sorted(folder.rglob("*")) if p.is_file()}


def _edit_like_xae(project_dir: Path, plcproj: Path) -> None:
    """What a user does in XAE: a POU in a new folder, its items, another library."""
    pou = project_dir / "POUs" / "Helpers" / "FB_Helper.TcPOU"
    pou.parent.mkdir(parents=True)
    pou.write_bytes(tcfiles.file_bytes(XAE_POU))
    text = tcfiles.file_text(plcproj.read_bytes())
    compile_end = text.index("  </ItemGroup>")  # the end of the Compile items
    text = text[:compile_end] + XAE_COMPILE + text[compile_end:]
    folders_end = text.index("  </ItemGroup>", text.index("<Folder "))
    text = text[:folders_end] + XAE_FOLDER + text[folders_end:]
    libraries_end = text.index("  </ItemGroup>", text.index("<PlaceholderReference "))
    text = text[:libraries_end] + XAE_PLACEHOLDER + text[libraries_end:]
    end = text.index("</Project>")
    text = text[:end] + XAE_TAIL + text[end:]
    plcproj.write_bytes(tcfiles.file_bytes(text))


def _assert_up_to_date(result, plc: Path, tmp_path: Path) -> None:
    """Every file the export owns equals a fresh export's, and the .plcproj lists it."""
    fresh = export_twincat(tmp_path / "fresh", plc_dir=plc)
    mine, theirs = _tree(result.project_dir), _tree(fresh.project_dir)
    for name, data in theirs.items():
        if not name.endswith(".plcproj"):
            assert mine.get(name) == data, f"{name} is not the export's"
    listed = {str(p) for p in plcproj_files(result.plcproj)}
    assert {n for n in theirs if not n.endswith(".plcproj") and n != MANIFEST_NAME} <= listed


def test_what_xae_added_survives_re_exports_and_the_export_stays_up_to_date(tmp_path, plc_copy):
    plc = plc_copy()
    out = tmp_path / "out"
    first = export_twincat(out, plc_dir=plc)
    _edit_like_xae(first.project_dir, first.plcproj)
    edited = _tree(first.project_dir)

    again = export_twincat(out, plc_dir=plc)
    assert not again.changed and not again.removed
    assert _tree(first.project_dir) == edited, "a re-export of unchanged sources changes no byte"

    (plc / "POUs" / "FB_EdgeCount.st").write_text(EDGE_FB, encoding="utf-8")
    grown = export_twincat(out, plc_dir=plc)
    assert grown.libraries == ["Tc2_Standard"]  # the export's own reference, next to XAE's Tc3_Module
    assert [p.name for p in grown.changed] == ["FB_EdgeCount.TcPOU", "GVL_Param_Build.TcGVL",
                                               "TtbBeltControl.plcproj", MANIFEST_NAME, "TtbBeltControl_PLCopen.xml"]
    text = tcfiles.file_text(grown.plcproj.read_bytes())
    for added in (XAE_COMPILE, XAE_FOLDER, XAE_PLACEHOLDER, XAE_TAIL):
        assert added in text, f"lost what XAE added:\n{added}"
    assert text.index("POUs\\FB_EdgeCount.TcPOU") < text.index("POUs\\Helpers\\FB_Helper.TcPOU")
    assert (grown.project_dir / "POUs" / "Helpers" / "FB_Helper.TcPOU").read_bytes() == edited[
        "POUs/Helpers/FB_Helper.TcPOU"]
    assert "POUs/Helpers/FB_Helper.TcPOU" in {str(p) for p in plcproj_files(grown.plcproj)}
    _assert_up_to_date(grown, plc, tmp_path)

    (plc / "POUs" / "FB_EdgeCount.st").unlink()
    shrunk = export_twincat(out, plc_dir=plc)
    assert [p.name for p in shrunk.removed] == ["FB_EdgeCount.TcPOU"]
    assert not (shrunk.project_dir / "POUs" / "FB_EdgeCount.TcPOU").exists()
    assert _tree(first.project_dir) == edited, "the POU and Tc2_Standard left; all XAE added is as it was"


def test_only_files_the_manifest_lists_are_removed(tmp_path, plc_copy):
    plc = plc_copy({"POUs/FB_EdgeCount.st": EDGE_FB})
    out = tmp_path / "out"
    result = export_twincat(out, plc_dir=plc)
    manifest = json.loads((result.project_dir / MANIFEST_NAME).read_text(encoding="utf-8"))
    assert manifest["files"]["POUs/FB_EdgeCount.TcPOU"] == digest(
        (result.project_dir / "POUs" / "FB_EdgeCount.TcPOU").read_bytes())
    assert "TtbBeltControl.plcproj" not in manifest["files"]
    assert manifest["plcproj"]["PlaceholderReference"] == ["Tc2_Standard"]
    assert "POUs\\FB_EdgeCount.TcPOU" in manifest["plcproj"]["Compile"]
    unlisted = result.project_dir / "Old" / "FB_Old.TcPOU"  # a TwinCAT file no export wrote
    unlisted.parent.mkdir()
    unlisted.write_bytes(tcfiles.file_bytes(XAE_POU.replace("FB_Helper", "FB_Old")))
    (plc / "POUs" / "FB_EdgeCount.st").unlink()
    again = export_twincat(out, plc_dir=plc)
    assert [p.name for p in again.removed] == ["FB_EdgeCount.TcPOU"]
    assert unlisted.is_file()
    text = again.plcproj.read_text(encoding="utf-8-sig")
    assert "FB_EdgeCount" not in text, "its Compile item went with it"
    assert '<PlaceholderReference Include="Tc2_Standard">' in text, "the sources still need Tc2_Standard"


def test_a_file_changed_since_the_last_export_is_refused_unless_forced(tmp_path):
    result = export_twincat(tmp_path)
    pou = result.project_dir / "POUs" / "Control" / "FB_RampGenerator.TcPOU"
    changed = pou.read_bytes().replace(b"</ST>", b"</ST>\r\n      <!-- edited in XAE -->", 1)
    pou.write_bytes(changed)
    manifest = (result.project_dir / MANIFEST_NAME).read_bytes()
    with pytest.raises(ExportError, match=r"POUs/Control/FB_RampGenerator.TcPOU \(changed since the last export\)"):
        export_twincat(tmp_path)
    assert pou.read_bytes() == changed and (result.project_dir / MANIFEST_NAME).read_bytes() == manifest
    forced = export_twincat(tmp_path, force=True)
    assert forced.overwritten == [pou] and pou.read_bytes() != changed
    assert not export_twincat(tmp_path).changed


def test_a_changed_file_the_sources_no_longer_have_is_kept_unless_forced(tmp_path, plc_copy):
    plc = plc_copy({"POUs/FB_EdgeCount.st": EDGE_FB})
    result = export_twincat(tmp_path / "out", plc_dir=plc)
    pou = result.project_dir / "POUs" / "FB_EdgeCount.TcPOU"
    pou.write_bytes(pou.read_bytes().replace(b"Count + 1", b"Count + 2"))
    (plc / "POUs" / "FB_EdgeCount.st").unlink()
    with pytest.raises(ExportError, match="FB_EdgeCount.TcPOU .changed since the last export, which wrote it"):
        export_twincat(tmp_path / "out", plc_dir=plc)
    assert pou.is_file()
    forced = export_twincat(tmp_path / "out", plc_dir=plc, force=True)
    assert forced.removed == [pou] and not pou.exists()


def test_a_file_in_the_way_that_no_export_wrote_is_refused(tmp_path, plc_copy):
    plc = plc_copy()
    result = export_twincat(tmp_path / "out", plc_dir=plc)
    mine = result.project_dir / "POUs" / "FB_EdgeCount.TcPOU"  # made in XAE, then added to the sources too
    mine.write_bytes(tcfiles.file_bytes(XAE_POU.replace("FB_Helper", "FB_EdgeCount")))
    (plc / "POUs" / "FB_EdgeCount.st").write_text(EDGE_FB, encoding="utf-8")
    with pytest.raises(ExportError, match=r"POUs/FB_EdgeCount.TcPOU \(not written by an earlier export\)"):
        export_twincat(tmp_path / "out", plc_dir=plc)
    assert b"FB_Helper" not in mine.read_bytes() and b"TON" in mine.read_bytes()


# An XAE project's .plcproj shape (written for this test): comments, an empty
# element written open and closed, an element leaving the default namespace.
XAE_PLCPROJ = """<?xml version="1.0" encoding="utf-8"?>
<Project DefaultTargets="Build" xmlns="http://schemas.microsoft.com/developer/msbuild/2003">
  <PropertyGroup>
    <!-- kept by hand -->
    <FileVersion>1.0.0.0</FileVersion>
    <ProjectGuid>{00000000-0000-0000-0000-000000000001}</ProjectGuid>
    <Name>Old</Name>
    <ProgramVersion>3.1.4026.13</ProgramVersion>
    <Company>Bench</Company>
    <Title>Old title</Title>
  </PropertyGroup>
  <PropertyGroup Condition=" '$(Configuration)' == 'Debug' ">
    <Title>Not the project's</Title>
  </PropertyGroup>
  <ItemGroup>
    <Compile Include="POUs\\MAIN.TcPOU">
      <SubType>Code</SubType>
    </Compile>
  </ItemGroup>
  <ItemGroup>
    <Folder Include="POUs" />
  </ItemGroup>
  <ItemGroup>
    <PlaceholderReference Include="Tc2_System">
      <DefaultResolution>Tc2_System, * (Beckhoff Automation GmbH)</DefaultResolution>
      <Namespace>Tc2_System</Namespace>
      <Parameters>
        <Parameter ListName="PARAM" xmlns="">
          <Key>STRING_LENGTH_EXP</Key>
          <Value></Value>
        </Parameter>
      </Parameters>
    </PlaceholderReference>
  </ItemGroup>
</Project>"""


def test_the_merge_edits_only_what_the_export_owns():
    project = tcfiles.PlcProject("TtbBeltControl", "Belt", "Exported", files=[
        PurePosixPath("POUs/Programs/PRG_Main.TcPOU"), PurePosixPath("PlcTask.TcTTO")],
        libraries=[tcfiles.LibraryReference("Tc2_Standard")])
    merged = merge_plcproj(XAE_PLCPROJ, project, {})
    owned = {kind: [include for include, _ in items] for kind, items in tcfiles.plcproj_items(project).items()}
    assert merge_plcproj(merged, project, owned) == merged, "merging again changes nothing"
    nothing = tcfiles.PlcProject("TtbBeltControl", "Belt", "Exported")
    back = merge_plcproj(merged, nothing, owned)
    expected = XAE_PLCPROJ
    for old, new in [("{00000000-0000-0000-0000-000000000001}", tcfiles.plcproj_properties(project)[2][1]),
                     ("<Name>Old</Name>", "<Name>TtbBeltControl</Name>"),
                     ("<Title>Old title</Title>", "<Title>Belt</Title>")]:
        expected = expected.replace(old, new, 1)
    added_properties = [line for line in back.splitlines() if line not in expected.splitlines()]
    assert all(line.startswith("    <") and line.endswith(">") for line in added_properties)
    assert [line for line in back.splitlines() if line not in added_properties] == expected.splitlines(), \
        "without the export's items, the project is XAE's again, but for the export's properties"
    assert "<ProgramVersion>3.1.4026.13</ProgramVersion>" in back and "<Title>Not the project's</Title>" in back
    assert "<Description>Exported</Description>" in back
    assert merged.index("PlcTask.TcTTO") < merged.index("POUs\\MAIN.TcPOU") < merged.index("PRG_Main"), \
        "the export's files join XAE's, by path"
    assert merged.index("Tc2_Standard") < merged.index("Tc2_System"), "among XAE's libraries, by name"


def test_the_checks_of_an_export_look_at_its_own_files_only(exported, tmp_path, blark_found):
    # blark_found has filled the checks' cache with the export's files: they parse from it
    from tools.twincat.cache import check_cache_dir
    from tools.twincat.verify import verify_export

    result = export_twincat(tmp_path)
    _edit_like_xae(result.project_dir, result.plcproj)
    again = export_twincat(tmp_path)
    report = verify_export(again, exported.sources, exported.layout, cache_dir=check_cache_dir() / "blark")
    assert report.passed, "\n".join(report.problems)
    assert report.files == len(again.files) and report.pous == again.pou_count


def test_a_folder_the_export_leaves_stays_while_xae_keeps_a_pou_in_it(tmp_path, plc_copy):
    plc = plc_copy({"POUs/Extra/FB_EdgeCount.st": EDGE_FB})
    result = export_twincat(tmp_path / "out", plc_dir=plc)
    helper = result.project_dir / "POUs" / "Extra" / "FB_Helper.TcPOU"
    helper.write_bytes(tcfiles.file_bytes(XAE_POU))
    text = tcfiles.file_text(result.plcproj.read_bytes())
    compile_end = text.index("  </ItemGroup>")
    text = text[:compile_end] + XAE_COMPILE.replace("Helpers", "Extra") + text[compile_end:]
    result.plcproj.write_bytes(tcfiles.file_bytes(text))
    (plc / "POUs" / "Extra" / "FB_EdgeCount.st").unlink()
    again = export_twincat(tmp_path / "out", plc_dir=plc)
    assert [p.name for p in again.removed] == ["FB_EdgeCount.TcPOU"] and helper.is_file()
    text = tcfiles.file_text(again.plcproj.read_bytes())
    assert '<Folder Include="POUs\\Extra" />' in text and "POUs\\Extra\\FB_Helper.TcPOU" in text
    assert "FB_EdgeCount" not in text
