"""The command-line help: fast (no numerics imported to print it), complete (every flag has
text and shows its default for its command), consistent (a flag means one thing in every
command), and the names the flag modules spell (cli/choices.py) are the library's."""

from __future__ import annotations

import argparse
import json
import re
import subprocess
import sys

import pytest

from floquet_breathers.cli import choices
from floquet_breathers.cli.main import COMMAND_MODULES, build_parser
from floquet_breathers.cli.parser import shown_default, shows_default, takes_value

#: Modules whose import makes ``--help`` slow; none may load before the arguments parse.
HEAVY = ("numba", "scipy", "h5py", "matplotlib", "xarray")

PARSER = build_parser()
COMMANDS: dict[str, argparse.ArgumentParser] = PARSER.get_default("commands")


def _documented(parser: argparse.ArgumentParser) -> list[argparse.Action]:
    """The options of a command that its help lists (hidden ones are deliberate)."""
    return [a for a in parser._actions
            if a.option_strings and a.help is not argparse.SUPPRESS]


def _help_of(parser: argparse.ArgumentParser, action: argparse.Action) -> str:
    return parser._get_formatter()._expand_help(action)


# -- fast: the numerics load only after parsing ----------------------------------------------
_PROBE = """
import contextlib, io, json, sys
from floquet_breathers.cli.main import main
heavy = {heavy!r}
seen = {{}}
for argv in {argvs!r}:
    with contextlib.redirect_stdout(io.StringIO()) as out:
        code = main(argv)
    seen[" ".join(argv)] = {{"code": code, "lines": out.getvalue().count("\\n"),
                            "loaded": sorted(m for m in heavy if m in sys.modules)}}
print(json.dumps(seen))
"""


def test_help_and_version_import_no_numerics():
    """``--help`` of the top level and of every command, and ``--version``, print their
    text without importing numba, scipy, h5py, matplotlib or xarray; ``--version`` and
    every command but ``params`` (whose defaults are the model's lab parameters) not even
    numpy.  One fresh interpreter runs them in turn, the ones that may load numpy last: a
    module loaded by any of them stays in sys.modules and is seen by the later ones."""
    light = [["--version"]] + [[name, "--help"] for name in COMMANDS if name != "params"]
    argvs = light + [["params", "--help"], ["--help"]]
    probe = _PROBE.format(heavy=(*HEAVY, "numpy"), argvs=argvs)
    done = subprocess.run([sys.executable, "-c", probe], capture_output=True, text=True,
                          check=True)
    seen = json.loads(done.stdout.strip().splitlines()[-1])
    for argv in argvs:
        result = seen[" ".join(argv)]
        allowed = [] if argv in light else ["numpy"]
        assert result["code"] == 0, (argv, result)
        assert set(result["loaded"]) <= set(allowed), f"{argv} imported {result['loaded']}"
    assert all(seen[f"{name} --help"]["lines"] > 10 for name in COMMANDS)


def test_a_command_alone_has_the_flags_it_has_among_all():
    """The parser built for one named command (the others bare names) declares exactly
    the flags, defaults and texts of that command in the whole parser."""
    def flags(parser: argparse.ArgumentParser) -> list[tuple]:
        return [(tuple(a.option_strings), a.dest, repr(a.default), a.help)
                for a in parser._actions]

    for name, whole in COMMANDS.items():
        alone = build_parser(name).get_default("commands")[name]
        assert flags(alone) == flags(whole), name


def test_every_command_module_is_registered_with_a_lazy_runner():
    """Each command names its runner as ``"<module>:<function>"``, and it resolves."""
    from floquet_breathers.cli.parser import resolve_command

    assert len(COMMANDS) == len(COMMAND_MODULES)
    for name, parser in COMMANDS.items():
        target = parser.get_default("func")
        assert isinstance(target, str) and target.partition(":")[0].endswith("_cmd"), name
        assert callable(resolve_command(target)), name


# -- complete: text and default of every flag ------------------------------------------------
@pytest.mark.parametrize("name", sorted(COMMANDS))
def test_every_flag_has_text(name):
    empty = [a.option_strings[0] for a in _documented(COMMANDS[name])
             if not (a.help or "").strip()]
    assert empty == [], f"{name}: flags without help text: {empty}"


@pytest.mark.parametrize("name", sorted(COMMANDS))
def test_every_value_flag_shows_its_default(name):
    """A flag that takes a value and has a default shows that value in its help, next to
    the word default (``(default: 0.1)``, ``default: the paper's d1 d2 = 0.0746114``,
    ``auto (default)``) - the default of this command, after its own set_defaults."""
    parser = COMMANDS[name]
    wrong = []
    for action in _documented(parser):
        if not shows_default(action):
            continue
        value = re.escape(shown_default(action.default))
        text = _help_of(parser, action)
        if not re.search(rf"default[^()]*?(?<![\w.]){value}(?![\w.])"
                         rf"|(?<![\w.]){value} \(default\)", text):
            wrong.append(f"{action.option_strings[0]} (default {action.default!r}): {text}")
    assert wrong == [], f"{name}:\n" + "\n".join(wrong)


@pytest.mark.parametrize("name", sorted(COMMANDS))
def test_a_value_flag_without_a_default_says_so(name):
    """A flag that takes a value but defaults to nothing says what happens when it is not
    given, or at least ``(default: none)``: no value flag is silent about its default."""
    parser = COMMANDS[name]
    silent = [a.option_strings[0] for a in _documented(parser)
              if takes_value(a) and "default" not in _help_of(parser, a)]
    assert silent == [], f"{name}: value flags that do not say their default: {silent}"


def test_traveling_shows_its_own_lattice_defaults():
    """``traveling`` defaults to kappa = 0.1 and d2 = 0, not the paper's lattice."""
    text = COMMANDS["traveling"].format_help()
    assert re.search(r"--kappa KAPPA\s+coupling kappa >= 0 \(default: 0\.1\)", text)
    assert re.search(r"--d2 D2\s+.*\(default: 0\)", text)
    assert "paper defaults" not in text


def test_defaults_are_shown_readably():
    assert shown_default(2.0943951023931953) == "2.0944"
    assert shown_default(("u", "p")) == "u,p"
    assert shown_default(()) == "none"


# -- consistent: one flag, one meaning -------------------------------------------------------
#: Flags whose text legitimately names what the command itself makes or reads (an output
#: file, a seed file, its ratio examples, its lattice in lab units ...).  The meaning is
#: the same; the words say what it is in that command.
PER_COMMAND_TEXT = {
    "--out", "--plot", "--json", "--from", "--ratio", "--resume", "--family", "--vary",
    "--save", "--checkpoint-every", "--no-retry", "--init", "--amplitude", "--sample-dt",
    "--Omega", "--mb", "--mm", "--delta", "--coupling-epsilon", "--theory",
}
#: Flags with the same spelling but another meaning in some command; renaming them would
#: break existing command lines, so they are listed, and no new one may join them.
KNOWN_CLASHES = {
    "--step": "traveling: s, sites advanced per T_F; elsewhere a continuation step",
    "--max-step": "traveling: the largest s listed; continue: the largest continuation step",
    "--dt": "simulate: the fixed step; dispersion, thermalize: the largest step",
    "--orders": "bands: the labels m, a range or a list; dispersion: K of m = -K..K",
    "--d0": "params: the lab distance [m]; elsewhere the scaled distance",
    "--Q": "params: gamma = omega_00 / Q; elsewhere gamma = omega_lin / Q",
    "--damping": "params: in 1/s; elsewhere scaled",
    "--drive-amplitude": "params: the base acceleration [m/s^2]; elsewhere A",
    "--drive-frequency": "params: in rad/s; elsewhere scaled",
    "--code": "response: repeatable, one breather branch (L/M/H entries) each; elsewhere "
              "the one coding of the breather",
}


def _meaning(text: str) -> str:
    """Help text without its default (which depends on the command)."""
    return re.sub(r"\s*\(default[^()]*\)", "", text).strip()


def test_a_flag_means_one_thing_in_every_command():
    texts: dict[str, dict[str, str]] = {}
    for name, parser in COMMANDS.items():
        for action in _documented(parser):
            texts.setdefault(action.option_strings[0], {})[name] = _meaning(
                _help_of(parser, action))
    differ = {flag: by for flag, by in texts.items() if len(set(by.values())) > 1}
    unexplained = sorted(set(differ) - PER_COMMAND_TEXT - set(KNOWN_CLASHES))
    assert unexplained == [], {flag: differ[flag] for flag in unexplained}
    # the lists stay true: each flag in them is still spelled in two or more commands
    assert all(len(texts.get(flag, {})) > 1 for flag in KNOWN_CLASHES)


# -- the names spelled in cli/choices.py are the library's -----------------------------------
def test_choices_are_the_libraries():
    from floquet_breathers.continuation.options import BAND_STOPS, PREDICTORS
    from floquet_breathers.continuation.parameter import ALIASES, DISSIPATIVE_FIELDS, PARAMETERS
    from floquet_breathers.integrators.schemes import DEFAULT_SCHEME, SCHEMES
    from floquet_breathers.integrators.stream import SAVE_CHOICES
    from floquet_breathers.integrators.tolerance import DEFAULT_TOL
    from floquet_breathers.model.params import (
        BOUNDARIES,
        MODULATIONS,
        PAPER_D0,
        PAPER_D2,
        PAPER_KAPPA,
    )
    from floquet_breathers.orbits.problem import FAMILIES, MODES
    from floquet_breathers.orbits.traveling_seeds import CENTRE_CHOICES
    from floquet_breathers.stability.krylov import AUTO_KRYLOV_SITES
    from floquet_breathers.sweeps.panorama import SPEC_FILE as PANORAMA_SPEC_FILE
    from floquet_breathers.sweeps.stability_map import SPEC_FILE as MAP_SPEC_FILE
    from floquet_breathers.thermal.dispersion import THEORIES
    from floquet_breathers.thermal.initial import INIT_KINDS
    from floquet_breathers.thermal.run import THERMOSTATS

    assert (choices.PAPER_KAPPA, choices.PAPER_D0, choices.PAPER_D2) == (
        PAPER_KAPPA, PAPER_D0, PAPER_D2)
    assert choices.MODULATIONS == tuple(MODULATIONS)
    assert choices.BOUNDARIES == tuple(BOUNDARIES)
    assert choices.SCHEME_ORDERS == {name: s.order for name, s in SCHEMES.items()}
    assert choices.SCHEME_NAMES == tuple(sorted(SCHEMES))
    assert choices.DEFAULT_SCHEME == DEFAULT_SCHEME
    assert choices.DEFAULT_TOL == DEFAULT_TOL
    assert choices.SAVE_CHOICES == tuple(SAVE_CHOICES)
    assert choices.MODE_NAMES == tuple(sorted(MODES))
    assert choices.FAMILIES == tuple(FAMILIES)
    assert choices.CENTRE_CHOICES == tuple(CENTRE_CHOICES)
    assert choices.AUTO_KRYLOV_SITES == AUTO_KRYLOV_SITES
    assert choices.PARAMETERS == tuple(PARAMETERS)
    assert choices.DISSIPATIVE_FIELDS == tuple(DISSIPATIVE_FIELDS)
    assert choices.DISSIPATIVE_ALIASES == tuple(ALIASES)
    assert choices.PREDICTORS == tuple(PREDICTORS)
    assert choices.BAND_STOPS == tuple(BAND_STOPS)
    assert choices.INIT_KINDS == tuple(INIT_KINDS)
    assert choices.THERMAL_THEORIES == tuple(THEORIES)
    assert choices.THERMOSTATS == tuple(THERMOSTATS)
    assert choices.PANORAMA_SPEC_FILE == PANORAMA_SPEC_FILE
    assert choices.STABILITY_MAP_SPEC_FILE == MAP_SPEC_FILE


def test_observable_names_are_the_streamed_ones():
    from floquet_breathers.cli.stream_flags import OBSERVABLE_NAMES
    from floquet_breathers.cli.streaming import OBSERVABLES

    assert tuple(OBSERVABLES) == OBSERVABLE_NAMES
