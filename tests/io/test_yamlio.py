"""Tests of nfc.io.yamlio: located loading (YAML 1.2), rejected YAML and files, the limits."""

import textwrap

import pytest

from nfc.errors import ConfigError, ScenarioError
from nfc.io.yamlio import (
    MAX_DEPTH,
    MAX_FILE_BYTES,
    MAX_NODES,
    LocatedDict,
    LocatedList,
    format_value,
    is_number,
    load_yaml,
    where,
)


def write(tmp_path, text, name="config.yaml"):
    path = tmp_path / name
    path.write_text(textwrap.dedent(text), encoding="utf-8")
    return path


def load_text(tmp_path, text):
    return load_yaml(write(tmp_path, text))


def error_of(tmp_path, text, error=ConfigError):
    """The message of the error that loading ``text`` raises, checked to be one line."""
    path = write(tmp_path, text)
    with pytest.raises(error) as info:
        load_yaml(path, error=error)
    message = str(info.value)
    assert "\n" not in message
    return message.replace(str(path), "FILE")


# --------------------------------------------------------------------------
# Loading


NESTED = """\
    name: demo
    speed:
      vt_mps: 152.4
      count: 3
    flags: [true, null]
    points:
      - [0, 1]
      - [2.5, -3]
    """


def test_mappings_and_lists_remember_file_and_lines(tmp_path):
    data = load_text(tmp_path, NESTED)
    assert isinstance(data, LocatedDict)
    assert data.source == str(tmp_path / "config.yaml")
    assert data.line == 1
    assert data.key_lines == {"name": 1, "speed": 2, "flags": 5, "points": 6}
    assert data["speed"].line == 3
    assert data["speed"].key_lines == {"vt_mps": 3, "count": 4}
    points = data["points"]
    assert isinstance(points, LocatedList)
    assert (points.line, points.item_lines) == (7, [7, 8])
    assert points[1].line == 8


def test_scalars_stay_plain_python_values(tmp_path):
    data = load_text(tmp_path, NESTED)
    assert data == {
        "name": "demo",
        "speed": {"vt_mps": 152.4, "count": 3},
        "flags": [True, None],
        "points": [[0, 1], [2.5, -3]],
    }
    assert type(data["speed"]["count"]) is int
    assert type(data["speed"]["vt_mps"]) is float
    assert type(data["flags"][0]) is bool


@pytest.mark.parametrize(
    "text, value", [("1e-3", 1e-3), ("2.5E3", 2500.0), ("-1e2", -100.0), ("1.0e+3", 1000.0)]
)
def test_exponent_floats_without_dot_or_sign_are_numbers(tmp_path, text, value):
    assert load_text(tmp_path, f"x: {text}\n")["x"] == value


@pytest.mark.parametrize("text, value", [("on", "on"), ("yes", "yes"), ("off", "off"),
                                         ("true", True), ("False", False), ("~", None)])
def test_yaml_1_2_booleans_are_true_and_false_only(tmp_path, text, value):
    assert load_text(tmp_path, f"x: {text}\n")["x"] == value


def test_aliases_share_the_anchored_value(tmp_path):
    data = load_text(tmp_path, "a: &p [1, 2]\nb: *p\n")
    assert data["b"] == [1, 2]
    assert data["b"].line == 1


def test_error_class_is_a_parameter(tmp_path):
    message = error_of(tmp_path, "a: 1\na: 2\n", error=ScenarioError)
    assert message.startswith("FILE:2: ")


@pytest.mark.parametrize(
    "text, expected",
    [
        ("a: 1\nb: 2\na: 3\n", "FILE:3: duplicate key 'a' (first defined at line 1)"),
        ("x:\n  k: 1\n  k: 2\n", "FILE:3: duplicate key 'k' (first defined at line 2)"),
        ("a: 1\n1: 2\n", "FILE:2: key 1 is not a string (quote it)"),
        ("true: 1\n", "FILE:1: key true is not a string (quote it)"),
        ("a:\n  ~: 1\n", "FILE:2: key null is not a string (quote it)"),
        ("base: &b {x: 1}\nother:\n  <<: *b\n", "FILE:3: merge keys ('<<') are not supported"),
        (
            "a: 1\nday: 2024-01-01\n",
            "FILE:2: unsupported YAML value '2024-01-01' of type timestamp (quote it if it is text)",
        ),
        ("a: 1\nb: !!set {x}\n", "FILE:2: unsupported YAML value of type set (quote it if it is text)"),
        ("a: !custom 1\n", "FILE:1: unsupported YAML value '1' of type !custom (quote it if it is text)"),
        (
            "a: !!python/object/apply:os.system [ls]\n",
            "FILE:1: unsupported YAML value of type python/object/apply:os.system (quote it if it is text)",
        ),
        ("a: !!binary aGk=\n", "FILE:1: unsupported YAML value 'aGk=' of type binary (quote it if it is text)"),
        ("", "FILE:1: file is empty, expected a mapping of keys"),
        ("# only a comment\n", "FILE:1: file is empty, expected a mapping of keys"),
        ("\n- 1\n- 2\n", "FILE:2: the top level must be a mapping of keys, got [1, 2]"),
        ("just text\n", "FILE:1: the top level must be a mapping of keys, got 'just text'"),
    ],
)
def test_rejected_content(tmp_path, text, expected):
    assert error_of(tmp_path, text) == expected


@pytest.mark.parametrize(
    "text, line, problem",
    [
        ("a: 1\nb: c: d\n", 2, "mapping values are not allowed here"),
        ("a: 1\n\tb: 2\n", 2, "found character '\\t' that cannot start any token"),
        ("a: [1, 2\nb: 3\n", 2, "expected ',' or ']'"),
        ("a: 1\n---\nb: 2\n", 2, "expected a single document in the stream"),
        ("a: 1\nb: \x07\n", 2, "special characters are not allowed"),
    ],
)
def test_yaml_syntax_errors_are_one_line_with_file_and_line(tmp_path, text, line, problem):
    message = error_of(tmp_path, text)
    assert message.startswith(f"FILE:{line}: invalid YAML: ")
    assert problem in message


def test_text_that_is_not_utf8_is_rejected_with_its_line(tmp_path):
    path = tmp_path / "latin1.yaml"
    path.write_bytes("a: 1\nb: caf\u00e9\n".encode("latin-1"))
    with pytest.raises(ConfigError, match=r"latin1\.yaml:2: file is not UTF-8 text$"):
        load_yaml(path)


def test_missing_file(tmp_path):
    path = tmp_path / "absent.yaml"
    with pytest.raises(ConfigError, match=r"absent\.yaml: cannot read file: No such file"):
        load_yaml(path)


def test_errors_carry_source_line_and_key(tmp_path):
    path = write(tmp_path, "a: 1\na: 2\n")
    with pytest.raises(ConfigError) as info:
        load_yaml(path)
    assert (info.value.source, info.value.line, info.value.key) == (str(path), 2, None)


@pytest.mark.parametrize("device", ["/dev/zero", "/dev/null"])
def test_issue8_a_device_is_refused_without_reading_it(device):
    """``nfc run /dev/zero`` read until memory ran out."""
    with pytest.raises(ConfigError, match=rf"^{device}: not a regular file"):
        load_yaml(device)


def test_issue8_a_directory_and_a_fifo_are_refused(tmp_path):
    import os

    fifo = tmp_path / "pipe.yaml"
    os.mkfifo(fifo)
    for path in (tmp_path, fifo):  # a FIFO would block the reader: never opened
        with pytest.raises(ConfigError, match="not a regular file"):
            load_yaml(path)


def test_issue8_a_file_larger_than_the_limit_is_refused_unread(tmp_path):
    path = tmp_path / "big.yaml"
    path.write_bytes(b"a: 1\n" + b"#" * MAX_FILE_BYTES)
    with pytest.raises(ConfigError) as info:
        load_yaml(path)
    assert str(info.value) == (f"{path}: file is larger than {MAX_FILE_BYTES} bytes (1 MiB), the "
                               "limit of a configuration file; nothing more was read")
    path.write_bytes(b"a: 1\n" + b"#" * (MAX_FILE_BYTES - 6) + b"\n")  # at the limit: read
    assert load_yaml(path) == {"a": 1}


def test_issue8_billion_laughs_is_refused(tmp_path):
    """Nine aliases of nine aliases of ...: 9**6 values from a few lines."""
    lines = ["a: &a [1, 2, 3, 4, 5, 6, 7, 8, 9]"]
    for prev, name in zip("abcde", "bcdef"):
        lines.append(f"{name}: &{name} [{', '.join(['*' + prev] * 9)}]")
    message = error_of(tmp_path, "\n".join(lines) + "\n")
    assert message == f"FILE:1: the file expands to more than {MAX_NODES} values (aliases of aliases?)"


def test_issue8_a_recursive_alias_is_refused(tmp_path):
    assert error_of(tmp_path, "a: &a [*a]\n") == f"FILE:1: values nest deeper than {MAX_DEPTH} levels"


@pytest.mark.parametrize("depth", [MAX_DEPTH + 1, 100_000])
def test_issue8_deep_nesting_is_refused(tmp_path, depth):
    message = error_of(tmp_path, "a: " + "[" * depth + "]" * depth + "\n")
    assert message == f"FILE:1: values nest deeper than {MAX_DEPTH} levels"


@pytest.mark.parametrize("text, shown, kind", [
    ("model: !!int c172x\n", "'c172x'", "int"),  # found by tests/test_fuzz.py
    ("model: !!int\n", "''", "int"),
    ("a: [1, !!float x]\n", "'x'", "float"),
    ("a: {b: !!bool maybe}\n", "'maybe'", "bool"),
])
def test_issue8_a_value_its_tag_does_not_fit_is_a_located_error(tmp_path, text, shown, kind):
    """``!!int c172x`` raised ruamel's ValueError (KeyError for ``!!bool``): a traceback."""
    path = write(tmp_path, text)
    with pytest.raises(ConfigError) as info:
        load_yaml(path)
    key = {"int": "model", "float": "a[1]", "bool": "a.b"}[kind]
    assert str(info.value) == (f"{path}:1: {key!r}: {shown} is not a valid {kind} (without "
                               "the tag, if it is text)")
    assert info.value.key == key


@pytest.mark.parametrize("digits, shown", [(400, "integer 10000000000000000000000000000"),
                                           (5000, "an integer of 5001 characters")])
def test_issue8_an_integer_beyond_a_float_is_a_located_error(tmp_path, digits, shown):
    """``vt_mps: 1e400`` written out as an integer overflowed the float conversion of
    every number field (OverflowError), and 5000 digits exceeded Python's int reading
    (ValueError): tracebacks."""
    message = error_of(tmp_path, "initial:\n  vt_mps: 1" + "0" * digits + "\n")
    assert message.startswith(f"FILE:2: 'initial.vt_mps': {shown}")
    assert message.endswith("is beyond the range of a number (about 1.8e308)")


def test_issue8_an_anchor_defined_again_is_read_without_a_warning(tmp_path):
    """ruamel printed a ReusedAnchorWarning of several lines on stderr; YAML 1.2 allows
    it (the alias names the latest anchor)."""
    import warnings

    with warnings.catch_warnings():
        warnings.simplefilter("error")
        assert load_text(tmp_path, "a: &x 1\nb: &x 2\nc: *x\n") == {"a": 1, "b": 2, "c": 2}


# --------------------------------------------------------------------------
# where, format_value


def test_where_names_node_key_and_item(tmp_path):
    data = load_text(tmp_path, NESTED)
    source = data.source
    assert where(data) == f"{source}:1"
    assert where(data, "points") == f"{source}:6"
    assert where(data["speed"], "count") == f"{source}:4"
    assert where(data["points"], 1) == f"{source}:8"
    # absent keys and items fall back to the line of their container
    assert where(data["speed"], "nothing") == f"{source}:3"
    assert where(data["points"], 5) == f"{source}:7"


def test_format_value_is_short_and_one_line():
    assert format_value(None) == "null"
    assert format_value(False) == "false"
    assert format_value("a\nb") == "'a\\nb'"
    assert format_value(2.5) == "2.5"
    long_text = format_value("x" * 200)
    assert len(long_text) == 60 and long_text.endswith("...")


def test_is_number():
    assert is_number(1) and is_number(1.5)
    assert not is_number(True) and not is_number("1") and not is_number(None)
