"""Hostile aircraft folders are refused before JSBSim sees them (pss/jsbsim_bridge/xml_safety.py).

Each hostile file is written here by hand (billion laughs, an external entity or DTD, a parameter
entity, a flat expansion past the text limit, includes that escape the root by '..', by an
absolute path and by a symlink, an oversized file, nesting too deep);
each must be refused with an XmlSafetyError (a PssError) naming the file and the element. The
shipped aircraft must pass, and the includes found must be exactly the file= attributes of the
shipped XML as counted here with a regular expression (an independent reading of the text).
"""

import os
import re
from pathlib import Path

import pytest

from pss.core.errors import PssError
from pss.jsbsim_bridge import xml_safety as xs

GOOD = """<?xml version="1.0"?>
<?xml-stylesheet type="text/xsl" href="http://jsbsim.sourceforge.net/JSBSim.xsl"?>
<fdm_config name="{name}" version="2.0" release="BETA">
  <propulsion>
    <engine file="{engine}"><thruster file="direct"/></engine>
  </propulsion>
  <system file="{system}"/>
</fdm_config>
"""


def _root(tmp_path, name="toy", engine="toyjet", system="toysys", text=None):
    """A JSBSim root with one aircraft, one engine, one thruster and one system file."""
    root = tmp_path / "root"
    (root / "aircraft" / name / "Systems").mkdir(parents=True)
    (root / "engine").mkdir()
    (root / "systems").mkdir()
    (root / "engine" / "toyjet.xml").write_text('<turbine_engine name="toyjet"/>')
    (root / "engine" / "direct.xml").write_text('<direct name="direct"/>')
    (root / "aircraft" / name / "Systems" / "toysys.xml").write_text('<system name="toysys"/>')
    (root / "aircraft" / name / f"{name}.xml").write_text(
        text if text is not None else GOOD.format(name=name, engine=engine, system=system))
    return root


def _refused(root, name, *fragments):
    with pytest.raises(xs.XmlSafetyError) as info:
        xs.check_aircraft(root, name)
    msg = str(info.value)
    for f in fragments:
        assert f in msg, msg
    assert isinstance(info.value, PssError)
    return msg


def test_a_plain_aircraft_passes_and_its_includes_resolve_in_jsbsim_order(tmp_path):
    root = _root(tmp_path)
    c = xs.check_aircraft(root, "toy")
    got = {(i.tag, i.path.relative_to(root.resolve()).as_posix()) for i in c.includes}
    assert got == {("engine", "engine/toyjet.xml"), ("thruster", "engine/direct.xml"),
                   ("system", "aircraft/toy/Systems/toysys.xml")}
    assert len(c.trees) == 4


BILLION_LAUGHS = """<?xml version="1.0"?>
<!DOCTYPE lolz [
 <!ENTITY lol "lol">
 <!ENTITY lol2 "&lol;&lol;&lol;&lol;&lol;&lol;&lol;&lol;&lol;&lol;">
 <!ENTITY lol3 "&lol2;&lol2;&lol2;&lol2;&lol2;&lol2;&lol2;&lol2;&lol2;&lol2;">
 <!ENTITY lol9 "&lol3;&lol3;&lol3;&lol3;&lol3;&lol3;&lol3;&lol3;&lol3;&lol3;">
]>
<fdm_config name="toy"><metrics>&lol9;</metrics></fdm_config>
"""


def test_billion_laughs_is_refused_at_its_first_nested_entity(tmp_path):
    # lol2 is the first entity whose value refers to another: nesting is what makes it explode
    root = _root(tmp_path, text=BILLION_LAUGHS)
    _refused(root, "toy", "aircraft/toy/toy.xml line 4", "<!ENTITY lol2>", "refers to other entities", "refused")


PLAIN_ENTITIES = """<?xml version="1.0"?>
<!DOCTYPE system [
  <!ENTITY on  "1"> <!-- as in the wheel's systems/Autopilot.xml -->
  <!ENTITY off "0">
]>
<fdm_config name="toy"><metrics><wingarea>&on;2&off;</wingarea></metrics></fdm_config>
"""


def test_an_internal_dtd_of_plain_text_entities_passes_and_expands(tmp_path):
    # the wheel's systems/Autopilot.xml and GNCUtilities.xml (c172x, c310, global5000) declare such
    # one-character entities; JSBSim's expat expands them, and so does the check
    root = _root(tmp_path, text=PLAIN_ENTITIES)
    c = xs.check_aircraft(root, "toy")
    assert c.tree().find("metrics/wingarea").text == "120"


@pytest.mark.parametrize("aircraft", ["c172x", "c310", "global5000"])
def test_the_wheel_aircraft_with_plain_entities_pass(aircraft):
    jsbsim = pytest.importorskip("jsbsim")
    c = xs.check_aircraft(Path(jsbsim.get_default_root_dir()), aircraft)
    assert any(p.name in ("Autopilot.xml", "GNCUtilities.xml") for p in c.trees)


@pytest.mark.parametrize("doctype, what", [
    ('<!DOCTYPE fdm_config SYSTEM "http://example.com/x.dtd">', "external DTD"),
    ('<!DOCTYPE fdm_config [<!ENTITY % p "x">]>', "parameter entity"),
    ('<!DOCTYPE fdm_config [<!ENTITY x "<a/>">]>', "markup"),
])
def test_external_dtds_parameter_entities_and_markup_are_refused(tmp_path, doctype, what):
    text = f'<?xml version="1.0"?>\n{doctype}\n<fdm_config name="toy"><metrics/></fdm_config>\n'
    _refused(_root(tmp_path, text=text), "toy", "aircraft/toy/toy.xml line 2", what)


def test_a_flat_expansion_past_the_text_limit_is_refused(tmp_path, monkeypatch):
    # no nesting, but many references to a long value: the expanded text is bounded per file
    monkeypatch.setattr(xs, "MAX_TEXT_CHARS", 10_000)
    text = ('<?xml version="1.0"?>\n<!DOCTYPE fdm_config [<!ENTITY w "' + "w" * 200 + '">]>\n'
            '<fdm_config name="toy"><metrics>' + "&w;" * 100 + "</metrics></fdm_config>\n")
    _refused(_root(tmp_path, text=text), "toy", "aircraft/toy/toy.xml", "10000 characters of text")


def test_external_entity_is_refused(tmp_path):
    secret = tmp_path / "secret.txt"
    secret.write_text("password")
    text = (f'<?xml version="1.0"?>\n<!DOCTYPE fdm_config [<!ENTITY x SYSTEM "file://{secret}">]>\n'
            '<fdm_config name="toy"><metrics>&x;</metrics></fdm_config>\n')
    root = _root(tmp_path, text=text)
    msg = _refused(root, "toy", "aircraft/toy/toy.xml line 2", "<!ENTITY x>", "external entity")
    assert "password" not in msg


def test_entity_in_an_included_file_is_refused_naming_that_file(tmp_path):
    root = _root(tmp_path)
    (root / "aircraft" / "toy" / "Systems" / "toysys.xml").write_text(BILLION_LAUGHS.replace("fdm_config", "system"))
    _refused(root, "toy", "aircraft/toy/Systems/toysys.xml line 4", "<!ENTITY lol2>")


def test_undeclared_entity_is_not_expanded(tmp_path):
    root = _root(tmp_path, text='<fdm_config name="toy"><metrics>&nothing;</metrics></fdm_config>')
    _refused(root, "toy", "aircraft/toy/toy.xml line 1", "not well-formed")


@pytest.mark.parametrize("include, why", [
    ("../../../../etc/passwd", "parent folder"),
    ("Systems/../../../secret", "parent folder"),
    ("/etc/passwd", "absolute path"),
])
def test_includes_escaping_the_root_are_refused(tmp_path, include, why):
    root = _root(tmp_path, system=include)
    _refused(root, "toy", "aircraft/toy/toy.xml line 7", f'<system file="{include}">', why)


def test_symlink_out_of_the_root_is_refused(tmp_path):
    outside = tmp_path / "outside.xml"
    outside.write_text('<system name="stolen"/>')
    root = _root(tmp_path, system="linked")
    os.symlink(outside, root / "aircraft" / "toy" / "Systems" / "linked.xml")
    _refused(root, "toy", '<system file="linked">', "outside the root", "symlink")


def test_aircraft_folder_symlinked_out_is_refused(tmp_path):
    elsewhere = _root(tmp_path / "b") / "aircraft" / "toy"
    root = tmp_path / "r"
    (root / "aircraft").mkdir(parents=True)
    os.symlink(elsewhere, root / "aircraft" / "toy")
    _refused(root, "toy", "outside the root")


def test_missing_include_is_refused(tmp_path):
    root = _root(tmp_path, engine="nosuchengine")
    _refused(root, "toy", '<engine file="nosuchengine">', "no such file", "aircraft/toy/Engines/", "engine/")


def test_oversized_file_is_refused_before_it_is_read(tmp_path, monkeypatch):
    root = _root(tmp_path)
    f = root / "aircraft" / "toy" / "toy.xml"
    with open(f, "ab") as fh:  # a sparse file of the limit + 1 byte: cheap to write, refused by its size
        fh.truncate(xs.MAX_FILE_BYTES + 1)
    _refused(root, "toy", "aircraft/toy/toy.xml", f"{xs.MAX_FILE_BYTES + 1} bytes")


def test_too_deep_and_too_many_elements_are_refused(tmp_path):
    deep = "<a>" * (xs.MAX_DEPTH + 1) + "</a>" * (xs.MAX_DEPTH + 1)
    root = _root(tmp_path, text=f'<fdm_config name="toy">{deep}</fdm_config>')
    _refused(root, "toy", "nested more than", "<a>")
    many = "<b/>" * xs.MAX_ELEMENTS
    root2 = _root(tmp_path / "m", text=f'<fdm_config name="toy">{many}</fdm_config>')
    _refused(root2, "toy", f"more than {xs.MAX_ELEMENTS} elements", "<b>")


def test_aircraft_name_cannot_leave_the_aircraft_folder(tmp_path):
    root = _root(tmp_path)
    _refused(root, "../toy", "plain folder name")


def test_shipped_f16_passes_with_every_include_of_its_text():
    jsbsim = pytest.importorskip("jsbsim")
    root = Path(jsbsim.get_default_root_dir())
    c = xs.check_aircraft(root, "f16")
    text = (root / "aircraft" / "f16" / "f16.xml").read_text()
    expected = len(re.findall(r'\bfile="[^"]+"', re.sub(r"<!--.*?-->", "", text, flags=re.S)))
    assert expected > 0
    assert sum(1 for i in c.includes if i.source == c.path) == expected
    assert all(i.path.is_file() for i in c.includes)
