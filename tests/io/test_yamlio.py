"""Tests of nfc.io.yamlio: located loading, rejected YAML, key checks and typed getters."""

import textwrap

import pytest

from nfc.errors import ConfigError, ScenarioError
from nfc.io.yamlio import (
    LocatedDict,
    LocatedList,
    Validator,
    check_keys,
    format_value,
    get_boolean,
    get_interval,
    get_list,
    get_mapping,
    get_number,
    get_positive_number,
    get_string,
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
        ("on: 1\n", "FILE:1: key true is not a string (quote it)"),
        ("a:\n  ~: 1\n", "FILE:2: key null is not a string (quote it)"),
        ("base: &b {x: 1}\nother:\n  <<: *b\n", "FILE:3: merge keys ('<<') are not supported"),
        (
            "a: 1\nday: 2024-01-01\n",
            "FILE:2: unsupported YAML value datetime.date(2024, 1, 1) of type date (quote it if it is text)",
        ),
        ("a: 1\nb: !!set {x}\n", "FILE:2: unsupported YAML value {'x'} of type set (quote it if it is text)"),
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
        ("a: !custom 1\n", 1, "could not determine a constructor for the tag '!custom'"),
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


# --------------------------------------------------------------------------
# where, format_value, check_keys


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


def test_check_keys_accepts_known_keys(tmp_path):
    data = load_text(tmp_path, "a: 1\nb: 2\n")
    check_keys(data, required=("a",), optional=("b", "c"), context="demo")


def test_check_keys_rejects_unknown_key(tmp_path):
    data = load_text(tmp_path, "aircraft: x\ndurations_s: 6\n")
    with pytest.raises(ConfigError) as info:
        check_keys(
            data, required=("aircraft", "duration_s"), optional=("commands",), context="scenario"
        )
    assert str(info.value) == (
        f"{data.source}:2: unknown key 'durations_s' in scenario "
        "(expected one of: aircraft, commands, duration_s)"
    )


def test_check_keys_lists_all_missing_keys(tmp_path):
    data = load_text(tmp_path, "top:\n  b: 1\n")
    with pytest.raises(ScenarioError) as info:
        check_keys(data["top"], required=("a", "b", "c"), context="top", error=ScenarioError)
    assert str(info.value) == f"{data.source}:2: missing keys 'a', 'c' in top"


def test_check_keys_accepts_sets_and_reports_missing_keys_sorted(tmp_path):
    data = load_text(tmp_path, "b: 1\n")
    with pytest.raises(ConfigError, match=r":1: missing keys 'a', 'c', 'd' in demo$"):
        check_keys(data, required={"d", "c", "b", "a"}, context="demo")


# --------------------------------------------------------------------------
# Typed getters


GETTERS = """\
    n_int: 3
    n_float: -2.5
    flag: true
    text: hello
    nan: .nan
    zero: 0
    block: {k: 1}
    items: [1, 2, 3]
    range: [-20, 90]
    bad_range: [5, 5]
    """


@pytest.fixture
def config(tmp_path):
    return load_text(tmp_path, GETTERS)


def message_of(call, *args, **kwargs):
    with pytest.raises(ConfigError) as info:
        call(*args, **kwargs)
    return str(info.value).split(":", 1)[1]  # drop the file; keep line and text


def test_is_number():
    assert is_number(1) and is_number(1.5)
    assert not is_number(True) and not is_number("1") and not is_number(None)


def test_get_number_returns_float(config):
    assert get_number(config, "n_int") == 3.0
    assert type(get_number(config, "n_int")) is float
    assert get_number(config, "n_float", minimum=-3, maximum=0) == -2.5


@pytest.mark.parametrize(
    "key, bounds, expected",
    [
        ("flag", {}, "3: 'flag' must be a finite number, got true"),
        ("text", {}, "4: 'text' must be a finite number, got 'hello'"),
        ("nan", {}, "5: 'nan' must be a finite number, got nan"),
        ("block", {}, "7: 'block' must be a finite number, got {'k': 1}"),
        ("n_float", {"minimum": 0}, "2: 'n_float' must be >= 0, got -2.5"),
        ("n_int", {"maximum": 2.5}, "1: 'n_int' must be <= 2.5, got 3"),
        ("absent", {}, "1: 'absent' is missing"),
    ],
)
def test_get_number_errors(config, key, bounds, expected):
    assert message_of(get_number, config, key, **bounds) == expected


def test_get_number_default_only_when_absent(config):
    assert get_number(config, "absent", default=7.0) == 7.0
    assert get_number(config, "absent", default=None) is None
    with pytest.raises(ConfigError):
        get_number(config, "text", default=7.0)


def test_get_positive_number(config):
    assert get_positive_number(config, "n_int") == 3.0
    assert get_positive_number(config, "absent", default=1.0) == 1.0
    assert message_of(get_positive_number, config, "zero") == "6: 'zero' must be > 0, got 0"
    assert message_of(get_positive_number, config, "n_float") == "2: 'n_float' must be > 0, got -2.5"
    assert message_of(get_positive_number, config, "n_int", maximum=1) == "1: 'n_int' must be <= 1, got 3"


def test_get_string(config):
    assert get_string(config, "text") == "hello"
    assert get_string(config, "text", choices=("hello", "bye")) == "hello"
    assert get_string(config, "absent", default="") == ""
    assert message_of(get_string, config, "n_int") == "1: 'n_int' must be a string, got 3"
    assert (
        message_of(get_string, config, "text", choices=("step", "linear"))
        == "4: 'text' must be one of: step, linear; got 'hello'"
    )


def test_get_mapping(config):
    assert get_mapping(config, "block") == {"k": 1}
    assert get_mapping(config, "absent", default=None) is None
    assert message_of(get_mapping, config, "items") == "8: 'items' must be a mapping of keys, got [1, 2, 3]"


def test_get_list_and_lengths(config):
    assert get_list(config, "items", min_items=3, max_items=3) == [1, 2, 3]
    assert message_of(get_list, config, "text") == "4: 'text' must be a list, got 'hello'"
    assert message_of(get_list, config, "items", min_items=4) == "8: 'items' must have at least 4 items, got [1, 2, 3]"
    assert message_of(get_list, config, "items", max_items=1) == "8: 'items' must have at most 1 item, got [1, 2, 3]"
    assert (
        message_of(get_list, config, "items", min_items=2, max_items=2)
        == "8: 'items' must be a list of exactly 2 items, got [1, 2, 3]"
    )


def test_getters_read_list_items_with_their_line(tmp_path):
    data = load_text(tmp_path, "pairs:\n  - [0, 1]\n  - [x, 2]\n")
    pairs = data["pairs"]
    assert get_number(get_list(pairs, 0), 1) == 1.0
    assert message_of(get_number, get_list(pairs, 1), 0) == "3: item 1 must be a finite number, got 'x'"
    assert (
        message_of(get_number, pairs[1], 0, name="time of point 2")
        == "3: time of point 2 must be a finite number, got 'x'"
    )
    assert message_of(get_list, pairs, 2) == "2: item 3 is missing"  # the list starts at its first "-"


def test_getters_raise_the_given_error_class(config):
    with pytest.raises(ScenarioError):
        get_number(config, "text", error=ScenarioError)
    with pytest.raises(ScenarioError):
        get_list(config, "text", error=ScenarioError)


def test_get_number_exclusive_bounds(config):
    assert get_number(config, "n_int", minimum=0, maximum=4, exclusive=True) == 3.0
    assert message_of(get_number, config, "zero", minimum=0, exclusive=True) == "6: 'zero' must be > 0, got 0"
    assert message_of(get_number, config, "n_int", maximum=3, exclusive=True) == "1: 'n_int' must be < 3, got 3"


def test_get_boolean(config):
    assert get_boolean(config, "flag") is True
    assert get_boolean(config, "absent", default=False) is False
    assert message_of(get_boolean, config, "n_int") == "1: 'n_int' must be true or false, got 3"


def test_get_interval(config):
    assert get_interval(config, "range") == (-20.0, 90.0)
    assert get_interval(config, "absent", default=None) is None
    assert message_of(get_interval, config, "bad_range") == "10: 'bad_range' must have low < high, got [5, 5]"
    assert (
        message_of(get_interval, config, "items")
        == "8: 'items' [low, high] must be a list of exactly 2 items, got [1, 2, 3]"
    )
    assert message_of(get_interval, config, "text") == "4: 'text' [low, high] must be a list, got 'hello'"


def test_defaults_apply_to_plain_default_mappings():
    assert get_number({}, "scale", default=1.0) == 1.0
    check_keys({}, optional=("alpha_deg",), context="envelope")


def test_validator_binds_the_error_class(config):
    v = Validator(ScenarioError)
    assert v.where(config, "text") == f"{config.source}:4"
    assert v.number(config, "n_int", minimum=0) == 3.0
    assert v.positive_number(config, "n_int") == 3.0
    assert v.string(config, "text") == "hello"
    assert v.choice(config, "text", ("hello", "bye")) == "hello"
    assert v.boolean(config, "flag") is True
    assert v.mapping(config, "block") == {"k": 1}
    assert v.list(config, "items", max_items=3) == [1, 2, 3]
    assert v.interval(config, "range") == (-20.0, 90.0)
    calls = [
        lambda: v.check_keys(config, optional=(), context="demo"),
        lambda: v.number(config, "text"),
        lambda: v.positive_number(config, "zero"),
        lambda: v.string(config, "n_int"),
        lambda: v.choice(config, "text", ("bye",)),
        lambda: v.boolean(config, "text"),
        lambda: v.mapping(config, "text"),
        lambda: v.list(config, "text"),
        lambda: v.interval(config, "bad_range"),
    ]
    for call in calls:
        with pytest.raises(ScenarioError):
            call()
