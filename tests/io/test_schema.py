"""Tests of nfc.io.schema: the number types and pydantic errors as one line at their YAML node."""
import textwrap
from typing import Annotated, Literal, Union

import pytest
from pydantic import Field

from nfc.errors import ConfigError, ScenarioError
from nfc.io.schema import Integer, Model, Number, invalid, number, validate
from nfc.io.yamlio import load_yaml


class Cat(Model):
    type: Literal["cat"] = "cat"
    lives: Integer = 9


class Dog(Model):
    type: Literal["dog"] = "dog"
    weight_kg: number(gt=0)


class Zoo(Model):
    name: str
    size_m: Number = 1.0
    colour: Literal["red", "green"] = "red"
    animals: tuple[Annotated[Union[Cat, Dog], Field(discriminator="type")], ...] = ()


def error_of(tmp_path, text: str, error=ConfigError) -> ConfigError:
    path = tmp_path / "zoo.yaml"
    path.write_text(textwrap.dedent(text), encoding="utf-8")
    with pytest.raises(error) as info:
        validate(Zoo, load_yaml(path), error, "zoo")
    assert "\n" not in str(info.value)
    assert info.value.source == str(path)
    return info.value


@pytest.mark.parametrize("text, line, key, message", [
    ("name: z\nsize_m: true\n", 2, "size_m", "'size_m' must be a finite number, got true"),
    ("name: z\nsize_m: '2'\n", 2, "size_m", "'size_m' must be a finite number, got '2'"),
    ("name: z\nsize_m: .inf\n", 2, "size_m", "'size_m' must be a finite number, got inf"),
    ("name: z\ncolour: blue\n", 2, "colour", "'colour' must be one of: red, green; got 'blue'"),
    ("size_m: 2\n", 1, "name", "missing key 'name' in zoo"),
    ("name: z\nsize: 2\n", 2, "size", "unknown key 'size' in zoo (expected one of: animals, "
     "colour, name, size_m)"),
    ("name: z\nanimals:\n  - {type: cat}\n  - {type: dog, weight_kg: 0}\n", 4,
     "animals[1].weight_kg", "'animals[1].weight_kg' must be > 0, got 0"),
    ("name: z\nanimals:\n  - {type: cat, lives: 8.5}\n", 3, "animals[0].lives",
     "'animals[0].lives' must be an integer, got 8.5"),
    ("name: z\nanimals:\n  - {type: cat, lives: true}\n", 3, "animals[0].lives",
     "'animals[0].lives' must be an integer, got true"),
    ("name: z\nanimals:\n  - {type: cat, bark: 1}\n", 3, "animals[0].bark",
     "unknown key 'bark' in animals[0] (expected one of: lives, type)"),
    ("name: z\nanimals:\n  - {type: cow}\n", 3, "animals[0].type",
     "'animals[0].type' must be one of: cat, dog; got 'cow'"),
    ("name: z\nanimals:\n  -\n    lives: 3\n", 4, "animals[0].type",
     "missing key 'type' in animals[0]"),
])
def test_errors_name_the_key_value_and_line(tmp_path, text, line, key, message):
    error = error_of(tmp_path, text)
    assert str(error) == f"{error.source}:{line}: {message}"
    assert (error.line, error.key) == (line, key)


def test_a_whole_number_may_be_written_as_a_float(tmp_path):
    path = tmp_path / "zoo.yaml"
    path.write_text("name: z\nanimals: [{type: cat, lives: 3.0}]\n", encoding="utf-8")
    cat = validate(Zoo, load_yaml(path), ConfigError, "zoo").animals[0]
    assert cat.lives == 3 and type(cat.lives) is int


def test_the_error_class_is_the_callers(tmp_path):
    assert isinstance(error_of(tmp_path, "size_m: 1\n", ScenarioError), ScenarioError)


def test_invalid_locates_an_item_below_the_value_checked(tmp_path):
    from pydantic import field_validator

    class Times(Model):
        times_s: tuple[Number, ...]

        @field_validator("times_s")
        @classmethod
        def _increasing(cls, times):
            for i in range(1, len(times)):
                if times[i] <= times[i - 1]:
                    raise invalid(f"at {times[i]:g} s does not increase", i)
            return times

    path = tmp_path / "t.yaml"
    path.write_text("times_s:\n  - 0\n  - 2\n  - 1\n", encoding="utf-8")
    with pytest.raises(ConfigError) as info:
        validate(Times, load_yaml(path), ConfigError, "times")
    assert str(info.value) == f"{path}:4: 'times_s[2]' at 1 s does not increase"
