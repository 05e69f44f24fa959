"""The commands are a plugin kind whose options come from their config models
(:mod:`locoframe.commands`): one declaration per option, and a plugin can add a command."""

from __future__ import annotations

import argparse
import json
from typing import Any

import pytest
from pydantic import Field

from locoframe import cli
from locoframe.commands.base import Command, Invocation
from locoframe.commands.options import CommandConfig, SeedOption, cli_of, options
from locoframe.hookspecs import hookimpl
from locoframe.registry import Registry, get_registry


def _leaves(parser: argparse.ArgumentParser, prefix: str = "") -> dict[str, Any]:
    """Command name -> its parser (``robot init`` for nested sub-commands)."""
    out = {}
    for action in parser._actions:
        if isinstance(action, argparse._SubParsersAction):
            for name, sub in action.choices.items():
                nested = _leaves(sub, f"{prefix}{name} ")
                out.update(nested or {f"{prefix}{name}": sub})
    return out


def test_every_option_is_a_field_of_the_command_model() -> None:
    """For each registered command: its options are exactly its model's fields (but the file
    tables), with the field's type of value (flag or not, choices), its description as help and
    no default of argparse's own (so a ``--config`` file's key is not overridden)."""
    registered = cli.commands()
    parsers = _leaves(cli._parser(registered))
    assert set(parsers) == set(registered)
    assert {"walk", "stability", "search", "robot init", "robot gait"} <= set(parsers)
    for name, parser in parsers.items():
        model = registered[name].Config
        actions = {a.dest: a for a in parser._actions if a.dest not in ("help", "config")}
        assert set(actions) == set(options(model)), name
        tables = {n for n, f in model.model_fields.items() if (f.alias or n) not in actions}
        assert all(cli_of(model.model_fields[t]).file_only for t in tables), (name, tables)
        for key, action in actions.items():
            info = options(model)[key]
            assert info.description and action.help.startswith(info.description), (name, key)
            assert action.default is None, (name, key)
            assert action.required == info.is_required(), (name, key)
            if info.annotation is bool:
                assert action.nargs == 0 and action.const is not info.default, (name, key)
        assert {"json"} <= set(actions)


def test_defaults_shown_in_help_are_the_models() -> None:
    """``--help`` shows each option's default from its field (one declaration)."""
    registered = cli.commands()
    walk = _leaves(cli._parser(registered))["walk"]
    text = " ".join(walk.format_help().split())
    assert "--duration DURATION seconds (default 20)" in text
    assert "--seed SEED random seed (default 0)" in text
    assert "--push PUSH random torso pushes of this force, N (default 0)" in text


def test_builtin_commands_sit_in_their_help_group() -> None:
    """``Command.group`` of each built-in names the group ``locoframe --help`` lists it in."""
    for name, cls in cli.commands().items():
        head = name.partition(" ")[0]
        assert head in cli.COMMAND_GROUPS[cls.group], name


class HelloConfig(SeedOption, CommandConfig):
    """``hello``: a command of a plugin."""

    times: int = Field(1, ge=1, le=5, description="how many greetings")
    who: str = Field("world", description="whom to greet")


class Hello(Command):
    """Greets ``--who``, ``--times`` times; fails (exit 1) for ``--who nobody``."""

    name = "hello"
    help = "greet someone (a plugin's command)"
    group = "fixtures"
    Config = HelloConfig

    def check(self, cfg: Any) -> None:
        """Nothing to load."""

    def run(self, cfg: Any, how: Invocation) -> dict[str, Any]:
        return {"greetings": [f"hello {cfg.who}"] * cfg.times, "seed": cfg.seed,
                "argv": how.argv}

    def exit_status(self, result: dict[str, Any]) -> int:
        return 1 if result["greetings"][0] == "hello nobody" else 0


class HelloPlugin:
    @hookimpl
    def locoframe_register_commands(self) -> list[type]:
        return [Hello]


@pytest.fixture
def with_hello(monkeypatch) -> Registry:
    """The installed plugins plus one registering ``hello`` through the hook."""
    import locoframe.registry
    import locoframe.session

    reg = Registry()
    reg.register(HelloPlugin(), name="hello_plugin", distribution="locoframe-hello",
                 version="0.1")
    monkeypatch.setattr(locoframe.registry, "get_registry", lambda: reg)
    monkeypatch.setattr(locoframe.session, "get_registry", lambda: reg)
    return reg


def _main(argv: list[str], capfd) -> tuple[int, str, str]:
    with pytest.raises(SystemExit) as exit_:
        cli.main(argv)
    out, err = capfd.readouterr()
    return exit_.value.code, out, err


def test_a_plugin_adds_a_command(with_hello, tmp_path, capfd) -> None:
    """A command registered through ``locoframe_register_commands`` runs with options made from
    its model, the ``--config`` precedence and errors of every command, in ``--help`` under its
    group and in ``plugins --json``."""
    status, out, _ = _main(["hello", "--times", "2", "--who", "you", "--json"], capfd)
    assert status == 0
    assert json.loads(out) == {"greetings": ["hello you"] * 2, "seed": 0,
                               "argv": ["hello", "--times", "2", "--who", "you", "--json"]}
    cfg = tmp_path / "hello.toml"
    cfg.write_text('times = 3\nwho = "file"\n')
    status, out, _ = _main(["hello", "--config", str(cfg), "--who", "flag", "--json"], capfd)
    assert json.loads(out)["greetings"] == ["hello flag"] * 3  # flag > file > default
    status, out, _ = _main(["hello", "--who", "nobody", "--json"], capfd)
    assert status == 1
    for argv, needle in ((["hello", "--times", "9"], "times"),
                         (["hello", "--times", "x"], "argument --times: invalid int value"),
                         (["hello", "--config", str(cfg), "--color", "red"], "--color")):
        status, out, err = _main(argv, capfd)
        assert status == 2 and out == "" and len(err.splitlines()) == 1, err
        assert err.startswith("locoframe: error: ") and needle in err, err
    cfg.write_text("times = 7\n")
    status, _, err = _main(["hello", "--config", str(cfg)], capfd)
    assert status == 2 and f"file {cfg}" in err and "times" in err, err
    status, out, _ = _main(["hello"], capfd)
    assert status == 0 and "hello world" in out  # the default table
    text = cli._parser().format_help()
    assert "  fixtures:\n    hello       greet someone (a plugin's command)" in text
    status, out, _ = _main(["plugins", "--json"], capfd)
    rows = {r["name"]: r for r in json.loads(out)["commands"]}
    assert rows["hello"]["distribution"] == "locoframe-hello"
    assert rows["walk"]["distribution"] == "locoframe"


def test_builtin_commands_are_registered_like_plugins() -> None:
    """Every built-in command comes through the hook (``plugins`` lists them)."""
    from locoframe.session import plugin_table

    names = {r["name"] for r in plugin_table()["commands"]}
    assert {"plugins", "stand", "walk", "check", "compare", "search", "stability", "transfer",
            "report", "pick", "render", "cpg-plot", "robot init", "robot check",
            "robot gait"} <= names
    assert get_registry().get("commands", "walk").Config.model_fields["duration"].default == 20


class Broken(Command):
    """A plugin's command whose options cannot be made."""

    name = "broken"
    help = "cannot be parsed"
    Config = dict  # type: ignore[assignment]


class BrokenPlugin:
    @hookimpl
    def locoframe_register_commands(self) -> list[type]:
        return [Broken]


def test_a_command_whose_options_cannot_be_made_is_left_out(with_hello, capfd) -> None:
    """One warning line names it; every other command still works."""
    with_hello.register(BrokenPlugin(), name="broken_plugin", distribution="locoframe-broken")
    status, out, err = _main(["hello", "--json"], capfd)
    assert status == 0 and json.loads(out)["greetings"] == ["hello world"]
    assert err.splitlines() == [f"locoframe: warning: command 'broken' ({__name__}.Broken) is "
                                "left out: its options cannot be made: TypeError: its Config "
                                "is <class 'dict'>, not a CommandConfig subclass"]
    status, _, err = _main(["broken"], capfd)
    assert status == 2 and "invalid choice: 'broken'" in err
