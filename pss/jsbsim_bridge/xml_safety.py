"""Check a JSBSim aircraft's XML before JSBSim parses it: no external DTD, only plain-text entities, includes inside the root.

An aircraft folder is user input (``pss import-jsbsim --root DIR``), and JSBSim reads it with its
own parser, which pss cannot configure. So before any JSBSim load, :func:`check_aircraft` reads
the aircraft file and every file it reaches through a ``file=`` attribute (systems, engines,
thrusters, and any other element that JSBSim loads from a file) with expat configured to refuse
what makes XML dangerous, and refuses with :class:`XmlSafetyError` (a :class:`~pss.core.errors.PssError`)
naming the file, the line and the element:

- a document type declaration that names an external DTD (``SYSTEM``/``PUBLIC``), and, in an
  internal DTD, any entity but a plain-text one: parameter entities, external entities
  (``SYSTEM "file:///etc/passwd"``), unparsed ones, and values that refer to other entities or
  hold markup (so no billion-laughs nesting can be written); at most :data:`MAX_ENTITIES` of them,
  each at most :data:`MAX_ENTITY_CHARS` long, and at most :data:`MAX_TEXT_CHARS` of text per file
  after expansion. The wheel's ``systems/Autopilot.xml`` and ``GNCUtilities.xml`` declare ten
  such one-character entities (``<!ENTITY on "1">``); an ``<?xml-stylesheet?>`` instruction is
  allowed and never fetched. An entity reference that is not declared is refused too;
- an include that is absolute, that names a parent folder (``..``), or that resolves (following
  symlinks) to a file outside the root; the aircraft folder and file themselves likewise;
- sizes: :data:`MAX_FILE_BYTES` per file, :data:`MAX_ELEMENTS` per file, :data:`MAX_DEPTH` levels
  of nesting, :data:`MAX_FILES` files and :data:`MAX_TOTAL_ELEMENTS` elements per aircraft.

Includes are resolved as JSBSim 1.3 resolves them (``FGModel``, ``FGFCS``, ``FGPropulsion``
``FindFullPathName``; ``.xml`` appended when the name has another extension): every include is
first looked up in the aircraft folder; a ``<system>`` then in its ``Systems/`` subfolder and the
root's ``systems/``, an ``<engine>`` or ``<thruster>`` in ``Engines/`` and the root's ``engine/``.
An include that is found nowhere is refused as well (JSBSim would fail on it with a less clear
message).

The limits stand far above the wheel of JSBSim 1.3.3 (largest file 124 kB, 1,267 elements,
13 levels deep: f22.xml, Short_S23-hydrodynamics.xml) and far below what exhausts memory.
"""

from __future__ import annotations

import os
import xml.etree.ElementTree as ET
import xml.parsers.expat as expat
from dataclasses import dataclass, field
from pathlib import Path

from ..core.errors import PssError

#: Largest XML file read, bytes (the wheel's largest is 124 kB).
MAX_FILE_BYTES = 4 * 1024 * 1024
#: Most elements in one file (wheel: 1,267).
MAX_ELEMENTS = 100_000
#: Deepest nesting of elements in one file (wheel: 13).
MAX_DEPTH = 64
#: Most entity declarations in one file's internal DTD (wheel: 10, systems/Autopilot.xml).
MAX_ENTITIES = 256
#: Longest entity value, characters (wheel: 1).
MAX_ENTITY_CHARS = 256
#: Most characters of text and attribute values in one file after entity expansion (a bound on
#: what a file of internal entities can expand to; the wheel's largest file has 124 kB in all).
MAX_TEXT_CHARS = 16 * 1024 * 1024
#: Most files one aircraft may reach through its includes (wheel: a few dozen).
MAX_FILES = 256
#: Most elements over all files of one aircraft.
MAX_TOTAL_ELEMENTS = 1_000_000


class XmlSafetyError(PssError, ValueError):
    """An aircraft XML file that pss refuses to hand to JSBSim; the message names file, line, element."""


@dataclass
class Include:
    """One ``file=`` attribute: where it stands and the file it resolves to."""

    source: Path
    line: int
    tag: str
    name: str
    path: Path


@dataclass
class CheckedAircraft:
    """The result of :func:`check_aircraft`: every file reached, parsed (``ElementTree`` roots)."""

    root: Path
    aircraft: str
    path: Path  # the aircraft file
    trees: dict[Path, ET.Element] = field(default_factory=dict)
    includes: list[Include] = field(default_factory=list)

    def tree(self) -> ET.Element:
        """The aircraft file's root element (``<fdm_config>``)."""
        return self.trees[self.path]

    def elements(self, tag: str):
        """Every element ``tag`` of the aircraft file and of every file it includes."""
        for t in self.trees.values():
            yield from t.iter(tag)


def _where(path: Path, root: Path) -> str:
    try:
        return str(path.relative_to(root))
    except ValueError:
        return str(path)


def parse_safely(path: Path, *, what: str | None = None) -> ET.Element:
    """Parse one XML file with no DTD, no entities, and the size limits of this module.

    Parameters
    ----------
    path : the file.
    what : how the file is named in errors (default: the path).

    Returns
    -------
    The root element; each element carries its line in the attribute ``__line__`` (:func:`line_of`).
    """
    name = what or str(path)
    try:
        size = os.stat(path).st_size
    except OSError as err:
        raise XmlSafetyError(f"{name}: cannot be read ({err.strerror})") from None
    if size > MAX_FILE_BYTES:
        raise XmlSafetyError(f"{name}: {size} bytes, more than the {MAX_FILE_BYTES} allowed for one XML file")
    with open(path, "rb") as fh:
        data = fh.read(MAX_FILE_BYTES + 1)
    if len(data) > MAX_FILE_BYTES:  # grew while we looked
        raise XmlSafetyError(f"{name}: more than the {MAX_FILE_BYTES} bytes allowed for one XML file")
    p = expat.ParserCreate()
    p.SetParamEntityParsing(expat.XML_PARAM_ENTITY_PARSING_NEVER)
    builder = ET.TreeBuilder()
    state = {"n": 0, "depth": 0, "entities": 0, "chars": 0}

    def refuse(kind: str, element: str):
        raise XmlSafetyError(f"{name} line {p.CurrentLineNumber}: {element}: {kind} refused (pss reads aircraft "
                             "XML with at most an internal DTD of plain text entities)")

    def start(tag, attrs):
        state["n"] += 1
        state["chars"] += sum(len(v) for v in attrs.values())
        state["depth"] += 1
        if state["n"] > MAX_ELEMENTS:
            raise XmlSafetyError(f"{name} line {p.CurrentLineNumber}: <{tag}>: more than {MAX_ELEMENTS} elements")
        if state["depth"] > MAX_DEPTH:
            raise XmlSafetyError(f"{name} line {p.CurrentLineNumber}: <{tag}>: nested more than {MAX_DEPTH} deep")
        el = builder.start(tag, attrs)
        el.set("__line__", str(p.CurrentLineNumber))

    def end(tag):
        state["depth"] -= 1
        builder.end(tag)

    def doctype(name_, system_id, public_id, has_internal_subset):
        if system_id is not None or public_id is not None:
            refuse("a document type declaration with an external DTD", f"<!DOCTYPE {name_} ...{system_id!r}>")

    def entity(entity_name, is_parameter, value, base, system_id, public_id, notation):
        el = f"<!ENTITY {'% ' if is_parameter else ''}{entity_name}>"
        if is_parameter:
            refuse("a parameter entity", el)
        if value is None:  # SYSTEM/PUBLIC, or NDATA
            refuse("an external entity", el)
        if any(ch in value for ch in "&%<"):
            refuse("an entity whose value refers to other entities or holds markup", el)
        if len(value) > MAX_ENTITY_CHARS:
            refuse(f"an entity value longer than {MAX_ENTITY_CHARS} characters", el)
        state["entities"] += 1
        if state["entities"] > MAX_ENTITIES:
            refuse(f"more than {MAX_ENTITIES} entity declarations", el)

    def text_data(text):
        state["chars"] += len(text)
        if state["chars"] > MAX_TEXT_CHARS:
            raise XmlSafetyError(f"{name} line {p.CurrentLineNumber}: more than {MAX_TEXT_CHARS} characters of text "
                                 "after entity expansion")
        builder.data(text)

    p.StartDoctypeDeclHandler = doctype
    p.EntityDeclHandler = entity
    p.UnparsedEntityDeclHandler = lambda entity, *a: refuse("an unparsed entity", f"<!ENTITY {entity}>")
    p.ExternalEntityRefHandler = lambda context, base, sysid, pubid: refuse("an external entity",
                                                                            f"reference to {sysid!r}")
    p.SkippedEntityHandler = lambda entity, is_param: refuse("an undeclared entity", f"&{entity};")
    p.StartElementHandler = start
    p.EndElementHandler = end
    p.CharacterDataHandler = text_data
    p.buffer_text = True
    p.ordered_attributes = False
    try:
        p.Parse(data, True)
    except expat.ExpatError as err:
        raise XmlSafetyError(f"{name} line {err.lineno}: not well-formed XML ({expat.errors.messages[err.code]})") \
            from None
    return builder.close()


def line_of(el: ET.Element) -> int:
    """The line of an element parsed by :func:`parse_safely` (0 if unknown)."""
    return int(el.get("__line__", 0))


def _inside(path: Path, root: Path) -> bool:
    try:
        path.relative_to(root)
        return True
    except ValueError:
        return False


def _search_dirs(tag: str, aircraft_dir: Path, root: Path) -> list[Path]:
    """The folders JSBSim 1.3 searches for an include of element ``tag`` (see the module docstring)."""
    if tag == "system":
        return [aircraft_dir, aircraft_dir / "Systems", root / "systems"]
    if tag in ("engine", "thruster"):
        return [aircraft_dir, aircraft_dir / "Engines", root / "engine"]
    return [aircraft_dir]


def resolve_include(tag: str, name: str, aircraft_dir: Path, root: Path, where: str) -> Path:
    """The file an include ``<tag file="name">`` reads, checked to lie inside ``root``."""
    element = f'<{tag} file="{name}">'
    if not name or "\x00" in name:
        raise XmlSafetyError(f"{where}: {element}: an empty or binary file name")
    pure = Path(name.replace("\\", "/"))
    if pure.is_absolute() or name.startswith(("/", "\\")) or (len(name) > 1 and name[1] == ":"):
        raise XmlSafetyError(f"{where}: {element}: an absolute path; includes must stay inside the root {root}")
    if ".." in pure.parts:
        raise XmlSafetyError(f"{where}: {element}: names a parent folder ('..'); includes must stay inside the "
                             f"root {root}")
    for d in _search_dirs(tag, aircraft_dir, root):
        cand = d / pure
        if cand.suffix != ".xml":
            cand = cand.with_name(cand.name + ".xml")
        if cand.is_file():
            real = cand.resolve()
            if not _inside(real, root):
                raise XmlSafetyError(f"{where}: {element}: resolves to {real}, outside the root {root} "
                                     "(a symlink out of the root)")
            return real
    raise XmlSafetyError(f"{where}: {element}: no such file in " +
                         ", ".join(_where(d, root) + "/" for d in _search_dirs(tag, aircraft_dir, root)))


def check_aircraft(root: str | Path, aircraft: str) -> CheckedAircraft:
    """Check ``root/aircraft/<aircraft>/<aircraft>.xml`` and everything it includes (module docstring).

    Parameters
    ----------
    root : the JSBSim root (with ``aircraft/``, ``engine/``, ``systems/``).
    aircraft : the aircraft name (its folder and file name).

    Returns
    -------
    CheckedAircraft with every parsed file.

    Raises
    ------
    XmlSafetyError naming the file, the line and the element.
    """
    root = Path(root).resolve()
    if not aircraft or "/" in aircraft or "\\" in aircraft or aircraft in (".", "..") or "\x00" in aircraft:
        raise XmlSafetyError(f"aircraft name {aircraft!r}: must be a plain folder name inside {root}/aircraft")
    folder = root / "aircraft" / aircraft
    path = folder / f"{aircraft}.xml"
    if not path.is_file():
        raise XmlSafetyError(f"{path}: no such aircraft file (JSBSim root {root})")
    real_folder, real = folder.resolve(), path.resolve()
    if not _inside(real_folder, root) or not _inside(real, root):
        raise XmlSafetyError(f"{_where(path, root)}: resolves to {real}, outside the root {root} (a symlink)")
    out = CheckedAircraft(root=root, aircraft=aircraft, path=real)
    todo = [real]
    total = 0
    while todo:
        f = todo.pop()
        if f in out.trees:
            continue
        if len(out.trees) >= MAX_FILES:
            raise XmlSafetyError(f"{_where(f, root)}: {aircraft} reaches more than {MAX_FILES} XML files")
        tree = parse_safely(f, what=_where(f, root))
        out.trees[f] = tree
        total += sum(1 for _ in tree.iter())
        if total > MAX_TOTAL_ELEMENTS:
            raise XmlSafetyError(f"{_where(f, root)}: {aircraft} has more than {MAX_TOTAL_ELEMENTS} elements in all")
        for el in tree.iter():
            name = el.get("file")
            if name is None:
                continue
            where = f"{_where(f, root)} line {line_of(el)}"
            target = resolve_include(el.tag, name, real_folder, root, where)
            out.includes.append(Include(f, line_of(el), el.tag, name, target))
            todo.append(target)
    return out


def outside_root_entries(root: Path):
    """An ``ignore`` for :func:`shutil.copytree`: skip entries that resolve outside ``root``.

    A copied aircraft folder must not carry the content of files that its symlinks point to
    outside the root (they are never read by JSBSim, as :func:`check_aircraft` shows, but a copy
    would disclose them).
    """
    root = Path(root).resolve()

    def ignore(folder, names):
        return [n for n in names if not _inside((Path(folder) / n).resolve(), root)]

    return ignore
