"""Mutations of input files: byte-level, length fields, text tokens and documents.

Every mutation is a function ``(data, rng) -> (mutant, label)`` over ``bytes``: ``rng``
is a seeded :class:`random.Random`, so a mutant is reproduced by its seed; ``label`` says
what was done (``"bitflip@1234x2"``), short enough for the outcome table.

* byte level (any file): bit flips, insertions, deletions, truncation, zeroed ranges,
  duplicated ranges;
* length fields: a length, count or offset found by walking the file's structure (MCAP
  records, ROS 1 bag records and header fields, SQLite page headers) is replaced by a huge,
  zero or off-by-one value;
* text (CSV, YAML, JSON): a number replaced by an extreme token (1e308, -2^63, NaN, an
  integer too big for a float or over 4300 digits), a word replaced by a long field, NUL
  bytes or terminal escape sequences, lines deleted, repeated or swapped;
* documents (YAML, JSON, also the JSON text inside them): one node replaced by an extreme
  value, deep nesting, a "billion laughs" alias bomb or a long list; keys removed or added.

:data:`OPERATORS` lists the mutations that apply to each kind of file.
"""

from __future__ import annotations

import json
import random
import re
import struct
from collections.abc import Callable, Iterator
from typing import Any, Literal

Mutation = Callable[[bytes, random.Random], tuple[bytes, str]]

# ---------------------------------------------------------------- byte level


def _span(rng: random.Random, size: int, longest: int) -> tuple[int, int]:
    """A random range [start, end) of at most ``longest`` bytes within ``size`` bytes."""
    start = rng.randrange(max(size, 1))
    return start, min(size, start + rng.randint(1, longest))


def bit_flip(data: bytes, rng: random.Random) -> tuple[bytes, str]:
    """Flip 1 to 8 random bits."""
    if not data:
        return b"\x00", "bitflip@empty"
    mutant = bytearray(data)
    count = rng.choice((1, 1, 1, 2, 4, 8))
    first = 0
    for index in range(count):
        position = rng.randrange(len(mutant))
        first = position if index == 0 else first
        mutant[position] ^= 1 << rng.randrange(8)
    return bytes(mutant), f"bitflip@{first}x{count}"


def insert_bytes(data: bytes, rng: random.Random) -> tuple[bytes, str]:
    """Insert 1 to 64 random, zero, 0xff or copied bytes at a random offset."""
    position = rng.randint(0, len(data))
    size = rng.choice((1, 1, 2, 4, 8, 64))
    kind = rng.choice(("random", "zero", "ff", "copy"))
    if kind == "random":
        payload = rng.randbytes(size)
    elif kind == "zero":
        payload = bytes(size)
    elif kind == "ff":
        payload = b"\xff" * size
    else:
        start = rng.randrange(max(len(data), 1))
        payload = data[start : start + size] or b"\x00"
    return data[:position] + payload + data[position:], f"insert@{position}+{len(payload)}"


def delete_range(data: bytes, rng: random.Random) -> tuple[bytes, str]:
    """Delete 1 to 4096 bytes at a random offset."""
    start, end = _span(rng, len(data), rng.choice((1, 4, 64, 4096)))
    return data[:start] + data[end:], f"delete@{start}-{end - start}"


def truncate(data: bytes, rng: random.Random) -> tuple[bytes, str]:
    """Cut the file at a random offset (sometimes just the last few bytes)."""
    if rng.random() < 0.3:
        keep = max(len(data) - rng.randint(1, 32), 0)
    else:
        keep = rng.randint(0, len(data))
    return data[:keep], f"truncate@{keep}"


def zero_range(data: bytes, rng: random.Random) -> tuple[bytes, str]:
    """Overwrite 1 to 256 bytes with zeros."""
    start, end = _span(rng, len(data), rng.choice((1, 4, 16, 256)))
    return data[:start] + bytes(end - start) + data[end:], f"zero@{start}-{end - start}"


def duplicate_range(data: bytes, rng: random.Random) -> tuple[bytes, str]:
    """Copy a range of up to 4096 bytes and insert it elsewhere (or right after itself)."""
    start, end = _span(rng, len(data), rng.choice((8, 64, 512, 4096)))
    at = end if rng.random() < 0.5 else rng.randint(0, len(data))
    return data[:at] + data[start:end] + data[at:], f"dup@{start}-{end - start}>{at}"


BYTE_MUTATIONS: tuple[Mutation, ...] = (
    bit_flip,
    insert_bytes,
    delete_range,
    truncate,
    zero_range,
    duplicate_range,
)

# ---------------------------------------------------------------- length fields

#: A field of a binary file: (offset, width in bytes, byte order, name).
Field = tuple[int, int, Literal["little", "big"], str]

_MCAP_MAGIC = b"\x89MCAP0\r\n"
_ROSBAG_MAGIC = b"#ROSBAG V2.0\n"
_SQLITE_MAGIC = b"SQLite format 3\x00"

# MCAP record layouts (https://mcap.dev/spec): u<n> integers, "s" a u32-prefixed string,
# "b4"/"b8" u32/u64-prefixed bytes, "m..." a u32-prefixed map, "rest" what remains.
_MCAP_LAYOUTS: dict[int, tuple[tuple[str, str], ...]] = {
    0x01: (("profile", "s"), ("library", "s")),
    0x02: (("summary_start", "u8"), ("summary_offset_start", "u8"), ("summary_crc", "u4")),
    0x03: (("id", "u2"), ("name", "s"), ("encoding", "s"), ("data", "b4")),
    0x04: (("id", "u2"), ("schema_id", "u2"), ("topic", "s"), ("encoding", "s"), ("meta", "mss")),
    0x05: (("channel_id", "u2"), ("sequence", "u4"), ("log_time", "u8"), ("publish_time", "u8")),
    0x06: (
        ("start_time", "u8"),
        ("end_time", "u8"),
        ("uncompressed_size", "u8"),
        ("uncompressed_crc", "u4"),
        ("compression", "s"),
        ("records", "b8"),
    ),
    0x07: (("channel_id", "u2"), ("entries", "mqq")),
    0x08: (
        ("start_time", "u8"),
        ("end_time", "u8"),
        ("chunk_start_offset", "u8"),
        ("chunk_length", "u8"),
        ("message_index_offsets", "mhq"),
        ("message_index_length", "u8"),
        ("compression", "s"),
        ("compressed_size", "u8"),
        ("uncompressed_size", "u8"),
    ),
    0x09: (
        ("log_time", "u8"),
        ("create_time", "u8"),
        ("name", "s"),
        ("media_type", "s"),
        ("data", "b8"),
        ("crc", "u4"),
    ),
    0x0A: (
        ("offset", "u8"),
        ("length", "u8"),
        ("log_time", "u8"),
        ("create_time", "u8"),
        ("data_size", "u8"),
        ("name", "s"),
        ("media_type", "s"),
    ),
    0x0B: (
        ("message_count", "u8"),
        ("schema_count", "u2"),
        ("channel_count", "u4"),
        ("attachment_count", "u4"),
        ("metadata_count", "u4"),
        ("chunk_count", "u4"),
        ("message_start_time", "u8"),
        ("message_end_time", "u8"),
        ("channel_message_counts", "mhq"),
    ),
    0x0C: (("name", "s"), ("metadata", "mss")),
    0x0D: (("offset", "u8"), ("length", "u8"), ("name", "s")),
    0x0E: (("group_opcode", "u1"), ("group_start", "u8"), ("group_length", "u8")),
    0x0F: (("data_section_crc", "u4"),),
}
_MAP_ITEMS = {"mss": ("s", "s"), "mqq": ("u8", "u8"), "mhq": ("u2", "u8")}


def _mcap_fields_of(data: bytes, start: int, end: int, depth: int = 0) -> Iterator[Field]:
    """Walk MCAP records in data[start:end]; yield each length, count and offset field."""
    at = start
    while at + 9 <= end:
        opcode = data[at]
        (length,) = struct.unpack_from("<Q", data, at + 1)
        yield at + 1, 8, "little", f"op{opcode:#04x}.length"
        content, after = at + 9, at + 9 + length
        if after > end:
            return
        yield from _mcap_record_fields(data, opcode, content, after, depth)
        at = after


def _mcap_record_fields(data: bytes, opcode: int, at: int, end: int, depth: int) -> Iterator[Field]:
    values: dict[str, Any] = {}
    for name, kind in _MCAP_LAYOUTS.get(opcode, ()):
        label = f"op{opcode:#04x}.{name}"
        if kind.startswith("u"):
            width = int(kind[1])
            if at + width > end:
                return
            values[name] = int.from_bytes(data[at : at + width], "little")
            if width > 1:
                yield at, width, "little", label
            at += width
        elif kind in ("s", "b4", "b8"):
            width = 8 if kind == "b8" else 4
            if at + width > end:
                return
            size = int.from_bytes(data[at : at + width], "little")
            yield at, width, "little", f"{label}.length"
            values[name] = (at + width, at + width + size)
            at += width + size
        else:  # a map: u32 byte length, then (key, value) pairs
            if at + 4 > end:
                return
            size = int.from_bytes(data[at : at + 4], "little")
            yield at, 4, "little", f"{label}.length"
            yield from _map_fields(data, at + 4, min(at + 4 + size, end), _MAP_ITEMS[kind], label)
            at += 4 + size
    records = values.get("records")
    if opcode == 0x06 and records is not None and depth == 0:
        compression = values.get("compression", (0, 0))
        if compression[0] == compression[1]:  # uncompressed: walk the records inside
            yield from _mcap_fields_of(data, records[0], min(records[1], end), depth + 1)


def _map_fields(
    data: bytes, at: int, end: int, kinds: tuple[str, str], label: str
) -> Iterator[Field]:
    while at < end:
        for kind in kinds:
            if kind == "s":
                if at + 4 > end:
                    return
                yield at, 4, "little", f"{label}.entry"
                at += 4 + int.from_bytes(data[at : at + 4], "little")
            else:
                width = int(kind[1])
                if at + width > end:
                    return
                yield at, width, "little", f"{label}.value"
                at += width


def mcap_fields(data: bytes) -> list[Field]:
    """The length, count and offset fields of an MCAP file (records inside plain chunks too)."""
    if not data.startswith(_MCAP_MAGIC):
        return []
    return list(_mcap_fields_of(data, len(_MCAP_MAGIC), len(data) - len(_MCAP_MAGIC)))


def _ros1_records(data: bytes, at: int, end: int, depth: int) -> Iterator[Field]:
    while at + 4 <= end:
        (header_length,) = struct.unpack_from("<I", data, at)
        yield at, 4, "little", "record.header_length"
        header_end = at + 4 + header_length
        if header_end + 4 > end:
            return
        fields: dict[str, tuple[int, int]] = {}
        cursor = at + 4
        while cursor + 4 <= header_end:
            (field_length,) = struct.unpack_from("<I", data, cursor)
            yield cursor, 4, "little", "header.field_length"
            body = data[cursor + 4 : min(cursor + 4 + field_length, header_end)]
            name, _, value = body.partition(b"=")
            start = cursor + 4 + len(name) + 1
            fields[name.decode("latin-1")] = (start, len(value))
            if len(value) in (4, 8) and name not in (b"op", b"topic", b"type", b"compression"):
                yield start, len(value), "little", f"header.{name.decode('latin-1')}"
            cursor += 4 + field_length
        (data_length,) = struct.unpack_from("<I", data, header_end)
        yield header_end, 4, "little", "record.data_length"
        data_start = header_end + 4
        op = fields.get("op")
        compression = fields.get("compression")
        is_chunk = op is not None and data[op[0] : op[0] + 1] == b"\x05"
        if is_chunk and compression is not None and depth == 0:
            name = data[compression[0] : compression[0] + compression[1]]
            if name == b"none":
                yield from _ros1_records(
                    data, data_start, min(data_start + data_length, end), depth + 1
                )
        at = data_start + data_length


def ros1_fields(data: bytes) -> list[Field]:
    """The length, count and offset fields of a ROS 1 bag (records inside plain chunks too)."""
    if not data.startswith(_ROSBAG_MAGIC):
        return []
    return list(_ros1_records(data, len(_ROSBAG_MAGIC), len(data), 0))


def sqlite_fields(data: bytes) -> list[Field]:
    """Header fields of an SQLite file and of each B-tree page header (big-endian)."""
    if not data.startswith(_SQLITE_MAGIC) or len(data) < 100:
        return []
    fields: list[Field] = [
        (16, 2, "big", "page_size"),
        (28, 4, "big", "page_count"),
        (32, 4, "big", "freelist_trunk"),
        (36, 4, "big", "freelist_count"),
        (40, 4, "big", "schema_cookie"),
        (52, 4, "big", "largest_root_page"),
    ]
    page_size = int.from_bytes(data[16:18], "big") or 65536
    for page in range(len(data) // page_size):
        at = page * page_size + (100 if page == 0 else 0)
        kind = data[at]
        if kind not in (2, 5, 10, 13):
            continue
        fields += [
            (at + 1, 2, "big", "page.first_freeblock"),
            (at + 3, 2, "big", "page.cell_count"),
            (at + 5, 2, "big", "page.content_start"),
        ]
        if kind in (2, 5):
            fields.append((at + 8, 4, "big", "page.right_child"))
    return fields


def _extreme(rng: random.Random, width: int, old: int, size: int) -> int:
    top = (1 << (8 * width)) - 1
    choices = [top, top >> 1, (top >> 1) + 1, 0, old + 1, max(old - 1, 0), size, size + 1]
    if width >= 4:
        choices += [10**9, size * 1024, 1 << 30]
    if width == 8:
        choices += [1 << 62, 1 << 32, 10**18]
    return rng.choice(choices) & top


def huge_length(
    scanner: Callable[[bytes], list[Field]],
) -> Mutation:
    """A mutation that sets one field found by ``scanner`` to an extreme value.

    Without structure (the scanner finds nothing) a random aligned 4- or 8-byte word is set.
    """

    def mutate(data: bytes, rng: random.Random) -> tuple[bytes, str]:
        fields = scanner(data)
        if fields:
            offset, width, order, name = rng.choice(fields)
        else:
            width = rng.choice((4, 8))
            offset = rng.randrange(max(len(data) - width, 1)) & ~(width - 1)
            order: Literal["little", "big"] = "little"
            name = "word"
        if offset + width > len(data):
            return data, f"length:{name}@{offset}=none"
        old = int.from_bytes(data[offset : offset + width], order)
        value = _extreme(rng, width, old, len(data))
        raw = value.to_bytes(width, order)
        return data[:offset] + raw + data[offset + width :], f"length:{name}@{offset}={value}"

    mutate.__name__ = f"huge_length_{scanner.__name__}"
    return mutate


# ---------------------------------------------------------------- text tokens

_NUMBER = re.compile(rb"-?\d+(?:\.\d+)?(?:[eE][-+]?\d+)?")
_WORD = re.compile(rb"[A-Za-z_][A-Za-z0-9_./-]*")

#: Numbers a file should never be trusted with.
EXTREME_NUMBERS: tuple[bytes, ...] = (
    b"1e308",
    b"-1e308",
    b"1.0e+309",
    b"1e-320",
    b"-9223372036854775808",
    b"9223372036854775808",
    b"18446744073709551616",
    b"1" + b"0" * 400,  # an integer too big for a float
    b"9" * 5000,  # over Python's 4300-digit int-string limit
    b"NaN",
    b"nan",
    b"inf",
    b"-inf",
    b".nan",
    b"-0",
    b"0",
    b"1e9",
    b"-1",
    b"\xc2\xb2",  # "²", a digit to str.isdigit but not to int()
    b"0x10",
    b"1_000",
)

#: Text a file should never be able to put on the user's terminal or into memory.
HOSTILE_TEXT: tuple[bytes, ...] = (
    b"A" * 140_000,  # over the csv module's 128 KiB field limit
    b"x" * 5000,
    b"\x00",
    b"a\x00b",
    b"\x1b[2J\x1b[31mred\x1b]0;title\x07",
    b"\x1b]8;;http://example.invalid\x07link\x1b]8;;\x07",
    b"\r",
    b"\xe2\x80\xae",  # right-to-left override
    b"\xff\xfe",  # not UTF-8
    b"",
    b'"',
    b"'",
    b"{",
    b"[",
    b"&a",
    b"*a",
    b"!!python/object:os.system",
    b"%",
    b"#",
)


def replace_number(data: bytes, rng: random.Random) -> tuple[bytes, str]:
    """Replace one number in a text file by an extreme token."""
    matches = list(_NUMBER.finditer(data))
    if not matches:
        return insert_bytes(data, rng)
    match = rng.choice(matches)
    token = rng.choice(EXTREME_NUMBERS)
    label = token[:12].decode("utf-8", "replace") + ("…" if len(token) > 12 else "")
    return data[: match.start()] + token + data[match.end() :], f"number@{match.start()}={label}"


def replace_word(data: bytes, rng: random.Random) -> tuple[bytes, str]:
    """Replace one word (a key, name or value) in a text file by hostile text."""
    matches = list(_WORD.finditer(data))
    if not matches:
        return insert_bytes(data, rng)
    match = rng.choice(matches)
    index = rng.randrange(len(HOSTILE_TEXT))
    return (
        data[: match.start()] + HOSTILE_TEXT[index] + data[match.end() :],
        f"text@{match.start()}=#{index}",
    )


def line_edit(data: bytes, rng: random.Random) -> tuple[bytes, str]:
    """Delete, repeat (up to 10 000 times), swap or blank lines of a text file."""
    lines = data.splitlines(keepends=True)
    if not lines:
        return insert_bytes(data, rng)
    index = rng.randrange(len(lines))
    action = rng.choice(("delete", "repeat", "swap", "blank", "reverse"))
    if action == "delete":
        del lines[index]
    elif action == "repeat":
        times = rng.choice((2, 10, 10_000))
        lines[index:index] = [lines[index]] * (times - 1)
        action = f"repeat{times}"
    elif action == "swap":
        other = rng.randrange(len(lines))
        lines[index], lines[other] = lines[other], lines[index]
    elif action == "blank":
        lines[index] = b"\n"
    else:
        lines[1:] = lines[:0:-1]
    return b"".join(lines), f"line-{action}@{index}"


def csv_edit(data: bytes, rng: random.Random) -> tuple[bytes, str]:
    """Change a CSV's shape: a cell removed or added, separators, line ends, a BOM, a column."""
    lines = data.splitlines()
    if not lines:
        return insert_bytes(data, rng)
    index = rng.randrange(len(lines))
    cells = lines[index].split(b",")
    action = rng.choice(("drop-cell", "add-cell", "semicolons", "crlf", "bom", "header", "const"))
    if action == "drop-cell":
        del cells[rng.randrange(len(cells))]
        lines[index] = b",".join(cells)
    elif action == "add-cell":
        cells.insert(rng.randrange(len(cells) + 1), rng.choice((b"", b"1", b"A" * 140_000)))
        lines[index] = b",".join(cells)
    elif action == "semicolons":
        lines = [line.replace(b",", b";") for line in lines]
    elif action == "crlf":
        return b"\r\n".join(lines) + b"\r\n", "csv-crlf"
    elif action == "bom":
        return b"\xef\xbb\xbf" + data, "csv-bom"
    elif action == "header":
        header = lines[0].split(b",")
        column = rng.randrange(len(header))
        header[column] = rng.choice((header[(column + 1) % len(header)], b"", b"x_m", b"t"))
        lines[0] = b",".join(header)
        index = column
    else:  # one column set to one value in every row
        column = rng.randrange(len(lines[0].split(b",")))
        token = rng.choice(EXTREME_NUMBERS[:10])
        for row in range(1, len(lines)):
            row_cells = lines[row].split(b",")
            if column < len(row_cells):
                row_cells[column] = token
                lines[row] = b",".join(row_cells)
        index = column
    return b"\n".join(lines) + b"\n", f"csv-{action}@{index}"


# ---------------------------------------------------------------- documents

_SENTINEL = "zzfuzz{}zz"


def _laughs(yaml: bool) -> str:
    """A value that expands to 10^9 elements through nested YAML aliases (JSON: a deep list)."""
    if not yaml:
        return "[" * 100_000 + "]" * 100_000
    levels = ["&a [lol,lol,lol,lol,lol,lol,lol,lol,lol,lol]"]
    for level in range(1, 9):
        name, inner = chr(ord("a") + level), chr(ord("a") + level - 1)
        levels.append(f"&{name} [" + ",".join([f"*{inner}"] * 10) + "]")
    return "[" + ", ".join(levels) + "]"


def _raw_values(yaml: bool) -> list[tuple[str, str]]:
    """(label, raw text) of extreme values, written in the syntax of YAML or JSON."""
    nan, inf = (".nan", ".inf") if yaml else ("NaN", "Infinity")
    escape = '"\\e[2J\\e]0;title\\a"' if yaml else '"\\u001b[2J\\u001b]0;title\\u0007"'
    nul = '"a\\0b"' if yaml else '"a\\u0000b"'
    return [
        ("1e308", "1.0e+308"),
        ("-1e308", "-1.0e+308"),
        ("inf", inf),
        ("nan", nan),
        ("1e-320", "1.0e-320"),
        ("-2^63", "-9223372036854775808"),
        ("2^64", "18446744073709551616"),
        ("10^400", "1" + "0" * 400),
        ("5000-digits", "9" * 5000),
        ("0", "0"),
        ("-1", "-1"),
        ("true", "true"),
        ("null", "null"),
        ("empty", '""'),
        ("superscript", '"²"'),
        ("list", "[]"),
        ("map", "{}"),
        ("long-string", '"' + "x" * 100_000 + '"'),
        ("escape", escape),
        ("nul", nul),
        ("nest-1000", "[" * 1000 + "]" * 1000),
        ("nest-100000", "[" * 100_000 + "]" * 100_000),
        ("laughs", _laughs(yaml)),
        ("long-list", "[" + ",".join(["1.5"] * 200_000) + "]"),
    ]


def _nodes(document: Any, path: tuple[Any, ...] = ()) -> Iterator[tuple[tuple[Any, ...], Any]]:
    yield path, document
    if isinstance(document, dict):
        for key, value in document.items():
            yield from _nodes(value, (*path, key))
    elif isinstance(document, list):
        for index, value in enumerate(document):
            yield from _nodes(value, (*path, index))


def _embedded(value: Any) -> Any:
    """The JSON document inside a string value, or None."""
    if isinstance(value, str) and value[:1] in "{[":
        try:
            return json.loads(value)
        except (ValueError, RecursionError):
            return None
    return None


def _mutate_tree(
    document: Any, rng: random.Random, yaml: bool, raws: dict[str, str]
) -> tuple[Any, str]:
    """Change one node of ``document``; values to write verbatim go into ``raws``."""
    nodes = list(_nodes(document))
    path, value = rng.choice(nodes[1:] or nodes)
    label = ".".join(map(str, path)) or "(root)"
    inner = _embedded(value)
    actions = ["raw", "raw", "raw"]
    if path:
        actions.append("delete")
    if isinstance(value, list) and value:
        actions.append("repeat")
    if isinstance(value, dict):
        actions.append("add-key")
    if inner is not None:  # JSON text inside a value: mutate that
        actions += ["inner"] * 6
    action = rng.choice(actions)
    if action == "delete":
        del _get(document, path[:-1])[path[-1]]
        return document, f"{label}:deleted"
    if action == "add-key":
        value[rng.choice(("zz_unknown", "", "\x1b[31m"))] = 1
        return document, f"{label}:key-added"
    if action == "repeat":
        times = rng.choice((2, 1000, 10_000))
        new: Any = value * times
        label += f":x{times}"
    elif action == "inner":
        inner_raws: dict[str, str] = {}
        changed, inner_label = _mutate_tree(inner, rng, False, inner_raws)
        new = _resolve(json.dumps(changed), inner_raws)
        label += f">{inner_label}"
    else:
        name, text = rng.choice(_raw_values(yaml))
        new = _SENTINEL.format(len(raws))
        raws[new] = text
        label += f"={name}"
    if not path:
        return new, label
    _get(document, path[:-1])[path[-1]] = new
    return document, label


def _get(document: Any, path: tuple[Any, ...]) -> Any:
    for key in path:
        document = document[key]
    return document


def _resolve(text: str, raws: dict[str, str]) -> str:
    """Put the verbatim values in place of their sentinels (quoted or not)."""
    for sentinel, raw in raws.items():
        for quoted in (f'"{sentinel}"', f"'{sentinel}'", sentinel):
            text = text.replace(quoted, raw)
    return text


def mutate_json(data: bytes, rng: random.Random) -> tuple[bytes, str]:
    """Parse a JSON document, change one node and write it back."""
    try:
        document = json.loads(data)
    except (ValueError, RecursionError):
        return replace_number(data, rng)
    raws: dict[str, str] = {}
    changed, label = _mutate_tree(document, rng, False, raws)
    return _resolve(json.dumps(changed, indent=1), raws).encode(), f"doc:{label}"


def mutate_yaml(data: bytes, rng: random.Random) -> tuple[bytes, str]:
    """Parse a YAML document, change one node and write it back."""
    import yaml

    try:
        document = yaml.safe_load(data)
    except (yaml.YAMLError, ValueError, RecursionError):
        return replace_number(data, rng)
    if not isinstance(document, (dict, list)):
        return replace_number(data, rng)
    raws: dict[str, str] = {}
    changed, label = _mutate_tree(document, rng, True, raws)
    text = yaml.safe_dump(changed, sort_keys=False, width=1 << 30, allow_unicode=True)
    return _resolve(text, raws).encode(), f"doc:{label}"


def mutate_json_text(data: bytes, rng: random.Random) -> tuple[bytes, str]:
    """Mutate JSON text held in a binary file's string (the frenet metadata), same length.

    The document is found between its first ``{"`` and the matching end; a number in it
    is replaced by an extreme token padded with spaces (JSON allows them) to the same
    length, so the file's length fields stay right.
    """
    start = data.find(b'{"')
    if start < 0:
        return bit_flip(data, rng)
    matches = [
        m for m in _NUMBER.finditer(data, start, start + 200_000) if m.end() - m.start() >= 3
    ]
    if not matches:
        return bit_flip(data, rng)
    match = rng.choice(matches)
    width = match.end() - match.start()
    tokens = (b"NaN", b"1e999", b"-1e999", b"1e308", b"-1", b"0", b"9" * width)
    token = rng.choice([t for t in tokens if len(t) <= width])
    padded = token + b" " * (width - len(token))
    label = f"json-in-place@{match.start()}={token[:8].decode()}"
    return data[: match.start()] + padded + data[match.end() :], label


# ---------------------------------------------------------------- per kind of file

_TEXT: tuple[tuple[Mutation, float], ...] = (
    (replace_number, 4.0),
    (replace_word, 2.0),
    (line_edit, 1.5),
    (bit_flip, 0.5),
    (insert_bytes, 0.5),
    (delete_range, 0.5),
    (truncate, 0.5),
    (duplicate_range, 0.5),
)
_BINARY: tuple[tuple[Mutation, float], ...] = (
    (bit_flip, 2.0),
    (insert_bytes, 1.0),
    (delete_range, 1.0),
    (truncate, 1.0),
    (zero_range, 1.0),
    (duplicate_range, 1.0),
)

#: Mutations (with their weights) for each kind of file.
OPERATORS: dict[str, tuple[tuple[Mutation, float], ...]] = {
    "mcap": (*_BINARY, (huge_length(mcap_fields), 3.0), (mutate_json_text, 1.0)),
    "ros1": (*_BINARY, (huge_length(ros1_fields), 3.0), (mutate_json_text, 1.0)),
    "sqlite": (*_BINARY, (huge_length(sqlite_fields), 2.0), (mutate_json_text, 1.0)),
    "csv": (*_TEXT, (csv_edit, 3.0)),
    "yaml": (*_TEXT, (mutate_yaml, 6.0)),
    "json": (*_TEXT, (mutate_json, 6.0)),
}


def mutate(data: bytes, kind: str, rng: random.Random) -> tuple[bytes, str]:
    """Apply one mutation for ``kind`` (a key of :data:`OPERATORS`), sometimes a byte-level one
    after it (never a second document mutation: the first may have planted an alias bomb).

    Returns:
        The mutant and the labels of what was done, joined by ``+``.
    """
    operators, weights = zip(*OPERATORS[kind], strict=True)
    (operator,) = rng.choices(operators, weights)
    data, label = operator(data, rng)
    if rng.random() < 0.2:
        data, second = rng.choice(BYTE_MUTATIONS)(data, rng)
        label += "+" + second
    return data, label
