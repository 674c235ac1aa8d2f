#!/usr/bin/python3
"""Writes the bad-input catalogue: tests/bad_input/cases/* and tests/bad_input/catalogue.json.

Every case is one small input file made from a valid base in tests/bad_input/base/ by one change,
plus the afc command line that reads it, the exit code, the text the message must contain and a
one-line description. tests/bad_input/bad_input_test.cpp runs them (ctest label `bad_input`).
Edit the CASES below and rerun (from anywhere):  /usr/bin/python3 tests/bad_input/make_cases.py

Frozen-file cases are "sealed" unless they test the checksum itself: their checksum is recomputed
after the change, so that the loader reaches the field at fault instead of stopping at
"checksum: mismatch". The checksum is sha256 over nlohmann_json's compact dump of the file without
"checksum" (keys sorted, no whitespace; runtime/io/src/frozen_file.cpp, canonical_text). Numbers
are kept as the exact text of the base file (which nlohmann wrote) and new numbers are written in
the form nlohmann prints them, so the canonical text below is byte-identical to nlohmann's; the
driver re-checks every sealed case with afc's own code (test SealedCasesHaveValidChecksums).
"""

import copy
import hashlib
import json
import os
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
BASE = os.path.join(HERE, "base")
CASES_DIR = os.path.join(HERE, "cases")


# --- JSON that keeps the text of every number -------------------------------------------------


class Num:
    """A JSON number kept as its text (nlohmann's shortest form for the files it wrote)."""

    def __init__(self, text):
        self.text = str(text)

    def __repr__(self):
        return self.text


def load_json(path):
    with open(path, encoding="utf-8") as f:
        return json.load(f, parse_float=Num, parse_int=Num)


def dump(value, indent=None, level=0):
    """Compact (indent None: the canonical text) or nlohmann-style pretty JSON."""
    if value is None:
        return "null"
    if value is True:
        return "true"
    if value is False:
        return "false"
    if isinstance(value, Num):
        return value.text
    if isinstance(value, (int, float)):
        raise TypeError("write numbers as Num('text') (nlohmann's form): %r" % (value,))
    if isinstance(value, str):
        return json.dumps(value, ensure_ascii=False)
    if isinstance(value, list):
        if not value:
            return "[]"
        if indent is None:
            return "[" + ",".join(dump(v) for v in value) + "]"
        pad = " " * (indent * (level + 1))
        items = [pad + dump(v, indent, level + 1) for v in value]
        return "[\n" + ",\n".join(items) + "\n" + " " * (indent * level) + "]"
    if isinstance(value, dict):
        if not value:
            return "{}"
        keys = sorted(value)
        if indent is None:
            return "{" + ",".join(json.dumps(k) + ":" + dump(value[k]) for k in keys) + "}"
        pad = " " * (indent * (level + 1))
        items = [pad + json.dumps(k) + ": " + dump(value[k], indent, level + 1) for k in keys]
        return "{\n" + ",\n".join(items) + "\n" + " " * (indent * level) + "}"
    raise TypeError(type(value))


def checksum(doc):
    rest = {k: v for k, v in doc.items() if k != "checksum"}
    return "sha256:" + hashlib.sha256(dump(rest).encode("utf-8")).hexdigest()


def neg(n):
    """-n in nlohmann's form (its shortest digits do not depend on the sign)."""
    return Num(n.text[1:] if n.text.startswith("-") else "-" + n.text)


# --- Bases ----------------------------------------------------------------------------------

with open(os.path.join(BASE, "tune.yaml"), encoding="utf-8") as f:
    TUNE = f.read()
FROZEN = {s: load_json(os.path.join(BASE, s + ".afc.json"))
          for s in ("gp_robust_fnn", "hybrid_petri_fnn", "observer_it2_fnn")}
for scheme, doc in FROZEN.items():
    if checksum(doc) != doc["checksum"]:
        sys.exit("make_cases.py: the canonical text of base/%s.afc.json does not reproduce its "
                 "checksum (nlohmann's canonical form changed?)" % scheme)

# afc design --print-defaults --scheme NAME for two of the schemes frozen as given.
SCHEME_TUNE = {}
for scheme in ("mimo_regularised_fuzzy", "observer_it2_fnn"):
    with open(os.path.join(BASE, scheme + "_tune.yaml"), encoding="utf-8") as f:
        SCHEME_TUNE[scheme] = f.read()

with open(os.path.join(BASE, "reproduce.yaml"), encoding="utf-8") as f:
    REPRODUCE = f.read()
with open(os.path.join(BASE, "care.json"), encoding="utf-8") as f:
    CARE = json.load(f)


# --- Case builders --------------------------------------------------------------------------

CASES = []
NAMES = set()


def place(text, anchor):
    """The 1-based line and column where `anchor` (unique in `text`) starts."""
    assert text.count(anchor) == 1, "place anchor not unique in the case: %r" % anchor
    at = text.index(anchor)
    line = text.count("\n", 0, at) + 1
    column = at - (text.rfind("\n", 0, at) + 1) + 1
    return line, column


def add(name, category, filename, text, args, message, description, exit_code=2, sealed=False,
        known_bug=None, where=None):
    """`where`: for a YAML case, the text in the case at whose start the field at fault is written
    (a mapping member's key, a list element, or the mapping a missing key belongs to); afc must
    print that line and column."""
    assert name not in NAMES, name
    NAMES.add(name)
    case = {"name": name, "category": category, "file": filename, "args": args,
            "exit_code": exit_code, "message": message, "description": description}
    if where is not None:
        case["line"], case["column"] = place(text, where) if isinstance(where, str) else where
    if sealed:
        case["sealed"] = True
    if known_bug:
        case["known_bug"] = known_bug
    CASES.append((case, text))


def edit_text(base, find, replace):
    assert base.count(find) == 1, "anchor not unique in the base: %r" % find
    return base.replace(find, replace)


def first(text, find, replace):
    """`text` with the first `find` (the controller's, in a frozen file's sorted keys) replaced."""
    assert find in text, "anchor missing in the base: %r" % find
    return text.replace(find, replace, 1)


def tune(name, category, find, replace, message, description, **kw):
    add(name, category, name + ".yaml", edit_text(TUNE, find, replace), "tune {input} --out {out}",
        message, description, **kw)


def tune_text(name, category, text, message, description, **kw):
    add(name, category, name + ".yaml", text, "tune {input} --out {out}", message, description,
        **kw)


def frozen(name, category, scheme, change, message, description, command="verify {input}",
           seal=True, **kw):
    """A frozen file: `change` edits a copy of the base document in place."""
    doc = copy.deepcopy(FROZEN[scheme])
    change(doc)
    if seal:
        doc["checksum"] = checksum(doc)
    add(name, category, name + ".afc.json", dump(doc, indent=2) + "\n", command, message,
        description, sealed=seal, **kw)


def frozen_text(name, category, text, message, description, command="verify {input}", **kw):
    add(name, category, name + ".afc.json", text, command, message, description, **kw)


def problem(name, category, equation, doc_or_text, message, description, **kw):
    text = doc_or_text if isinstance(doc_or_text, str) else json.dumps(doc_or_text) + "\n"
    add(name, category, name + ".json", text, "solve " + equation + " {input}", message,
        description, **kw)


def reproduce(name, category, find, replace, message, description, **kw):
    add(name, category, name + ".yaml", edit_text(REPRODUCE, find, replace),
        "reproduce {input} --out {out}", message, description, **kw)


def setter(*path_and_value):
    """change(doc): doc[path...] = value."""
    *path, value = path_and_value

    def change(doc):
        node = doc
        for key in path[:-1]:
            node = node[key]
        node[path[-1]] = value
    return change


def deleter(*path):
    def change(doc):
        node = doc
        for key in path[:-1]:
            node = node[key]
        del node[path[-1]]
    return change


GP = "gp_robust_fnn"
HY = "hybrid_petri_fnn"
OB = "observer_it2_fnn"

# --- afc tune configs (base/tune.yaml) ---------------------------------------------------------

tune_text("tune_empty_file", "truncated", "",
          "expected a mapping at the top level",
          "an empty config: nothing to read")
TRUNCATED = TUNE[:TUNE.index("  reference: {shape: sine, amplitude: 0.1047") + 30]
tune_text("tune_truncated_mid_mapping", "truncated", TRUNCATED,
          "end of map flow not found",
          "the file stops inside a flow mapping: a YAML syntax error at the line where the file "
          "ends (yaml-cpp places the end of the stream in column 1)",
          where=(TRUNCATED.count("\n") + 1, 1))
tune_text("tune_truncated_section", "truncated", TUNE[:TUNE.index("\ntuning:") + 1],
          "tuning: missing",
          "the file stops before the tuning section (placed at the top-level mapping)",
          where="format: afc-tune")
tune("tune_wrong_format", "format and version", "format: afc-tune", "format: afc-params",
     "format: expected \"afc-tune\"",
     "a config of another afc format",
     where="format: afc-params")
tune("tune_future_version", "format and version", "version: 1", "version: 2",
     "version: only version 1 is supported",
     "a config from a newer afc",
     where="version: 2")
tune("tune_unknown_scheme", "unknown scheme", "scheme: gp_robust_fnn", "scheme: gp_robust_fnx",
     "controller.scheme: unknown scheme 'gp_robust_fnx' (known: gp_robust_fnn, "
     "mimo_regularised_fuzzy, observer_it2_fnn, hybrid_petri_fnn, hinf_tracking)",
     "a misspelt scheme name",
     where="scheme: gp_robust_fnx")
tune("tune_unknown_key", "unknown or missing key", "\ntuning:\n", "\ntunning: {}\ntuning:\n",
     "tunning: unknown key (expected one of: format, version, name, plant, scenario, controller, "
     "tuning)",
     "a misspelt top-level section next to the right one",
     where="tunning: {}")
tune("tune_missing_field", "unknown or missing key", "    learning_rate: 10.0\n", "",
     "controller.adaptation.learning_rate: missing",
     "a required field left out",
     where="adaptation:")
tune("tune_duplicate_key", "unknown or missing key", "  plant_step: 1.0e-4\n",
     "  plant_step: 1.0e-4\n  plant_step: 1.0e-3\n",
     "scenario.plant_step: duplicate key (first given on line 17)",
     "a key given twice (YAML would silently keep one)",
     where="plant_step: 1.0e-3")
tune("tune_wrong_type_string", "wrong type", "learning_rate: 10.0", "learning_rate: fast",
     "controller.adaptation.learning_rate: expected a number, got a string",
     "a word where a number belongs",
     where="learning_rate: fast")
tune("tune_wrong_type_integer", "wrong type", "max_evaluations: 2", "max_evaluations: 2.5",
     "tuning.max_evaluations: expected an integer, got a number",
     "a fraction where a count belongs",
     where="max_evaluations: 2.5")
tune("tune_wrong_type_list", "wrong type", "radii: [30.0, 30.0, 30.0, 15.0]", "radii: 30.0",
     "controller.adaptation.radii: expected a list, got a number",
     "a scalar where a list belongs",
     where="radii: 30.0")
tune("tune_wrong_type_mapping", "wrong type", "b_hat: {floor: 0.05, projection: false}",
     "b_hat: 0.05",
     "controller.b_hat: expected a mapping, got a number",
     "a scalar where a mapping belongs",
     where="b_hat: 0.05")
tune("tune_wrong_size_radii", "wrong dimensions", "radii: [30.0, 30.0, 30.0, 15.0]",
     "radii: [30.0, 15.0]",
     "controller.adaptation.radii: expected 4 numbers, got 2",
     "one radius per consequent block (n + 2 = 4) is required",
     where="radii: [30.0, 15.0]")
tune("tune_wrong_size_lyapunov_q", "wrong dimensions", "lyapunov_q: [[10.0, 0.0], [0.0, 10.0]]",
     "lyapunov_q: [[10.0, 0.0, 0.0], [0.0, 10.0, 0.0], [0.0, 0.0, 10.0]]",
     "controller.lyapunov_q: expected 2 rows, got 3",
     "Q must be n x n for the second-order pendulum",
     where="lyapunov_q:")
tune("tune_wrong_size_inputs", "wrong dimensions",
     "      - {min: -50.0, max: 50.0, sets: 2}\n", "",
     "controller.memberships.inputs: expected n + 1 = 3 inputs (x_0 then u_0)",
     "the u_0 input of the fuzzy system left out",
     where="inputs:")
tune("tune_wrong_size_initial_state", "wrong dimensions",
     "initial_state: [0.10471975511965977, 0.0]",
     "initial_state: [0.10471975511965977, 0.0, 0.0]",
     "scenario.initial_state: expected 2 values",
     "three initial states for a two-state plant",
     where="initial_state:")
# The plant section and tuning.scenarios.cases (cli/src/plant_config.cpp, scenario_cases.cpp).
CASES_LAST = "    - {name: learning_rate, min: 1.0, max: 200.0, scale: log}\n"
tune("tune_unknown_plant_type", "unknown scheme", "type: inverted_pendulum",
     "type: inverted_pendulm",
     "plant.type: unknown plant type 'inverted_pendulm' (known: inverted_pendulum, planar_arm, "
     "uniform_rod_arm, fixed_spring_pendulums, moving_spring_pendulums, flexible_joint, "
     "flexible_joint_companion, gyroscope, gyroscope_surrogate, parameter_drift, equations)",
     "a misspelt plant type",
     where="type: inverted_pendulm")
tune("tune_negative_mass", "range", "pole_mass: 0.1", "pole_mass: -0.1",
     "plant.pole_mass: must be > 0",
     "a negative pole mass",
     where="pole_mass: -0.1")
tune("tune_case_unknown_key", "unknown or missing key", CASES_LAST,
     CASES_LAST + "  scenarios:\n    cases:\n      - {name: a, durration: 1.0}\n",
     "tuning.scenarios.cases[0].durration: unknown key (expected one of: name, plant, "
     "initial_state, reference, references, disturbance, disturbances, measurement_noise)",
     "a scenario case replacing a key cases do not replace (misspelt)",
     where="durration: 1.0")
tune("tune_case_key_the_plant_lacks", "unknown or missing key", CASES_LAST,
     CASES_LAST + "  scenarios:\n    cases:\n      - {name: heavy, plant: {m1: 2.0}}\n",
     "tuning.scenarios.cases[0].plant.m1: plant type inverted_pendulum has no key 'm1' (its keys: "
     "preset, cart_mass, pole_mass, half_length, gravity)",
     "a scenario case overriding a key of another plant type (the planar arm's m1)",
     where="m1: 2.0")
tune("tune_case_wrong_size_initial_state", "wrong dimensions", CASES_LAST,
     CASES_LAST + "  scenarios:\n    cases:\n"
     "      - {name: far, initial_state: [0.3, 0.0, 0.0]}\n",
     "tuning.scenarios.cases[0].initial_state: expected 2 values",
     "a scenario case with three initial states for the two-state pendulum",
     where="initial_state: [0.3, 0.0, 0.0]")
tune("tune_nan", "NaN/Inf", "learning_rate: 10.0", "learning_rate: .nan",
     "controller.adaptation.learning_rate: must be finite",
     "a YAML NaN",
     where="learning_rate: .nan")
tune("tune_inf", "NaN/Inf", "duration: 0.05", "duration: .inf",
     "scenario.duration: must be finite",
     "an infinite simulation",
     where="duration: .inf")
tune("tune_negative_inf", "NaN/Inf", "switching_gain: 20.0", "switching_gain: -.inf",
     "controller.robust.switching_gain: must be finite",
     "a YAML minus infinity",
     where="switching_gain: -.inf")
tune("tune_null", "NaN/Inf", "learning_rate: 10.0", "learning_rate: ~",
     "controller.adaptation.learning_rate: missing: the value is null",
     "an explicit null is not a default",
     where="learning_rate: ~")
tune("tune_negative_width", "negative widths",
     "{min: -0.5235987755982988, max: 0.5235987755982988, sets: 2}\n      - {min: -50.0",
     "{min: -0.5235987755982988, max: 0.5235987755982988, sets: 2, width: -1.0}\n"
     "      - {min: -50.0",
     "controller.memberships.inputs[1].width: must be > 0, got -1",
     "a Gaussian of negative width",
     where="width: -1.0")
tune("tune_zero_width", "negative widths", "{min: -50.0, max: 50.0, sets: 2}",
     "{min: -50.0, max: 50.0, sets: 2, width: 0.0}",
     "controller.memberships.inputs[2].width: must be > 0, got 0",
     "a Gaussian of zero width (division by zero)",
     where="width: 0.0")
tune("tune_zeta_above", "zeta outside [1, 2]", "zeta: 2.0", "zeta: 2.5",
     "controller.adaptation.zeta: must lie in [1, 2]",
     "projection band wider than the theory allows",
     where="zeta: 2.5")
tune("tune_zeta_below", "zeta outside [1, 2]", "zeta: 2.0", "zeta: 0.99",
     "controller.adaptation.zeta: must lie in [1, 2]",
     "outer radius inside the inner one",
     where="zeta: 0.99")
tune("tune_non_hurwitz_gains", "non-Hurwitz gains", "pole_rate: 1.0", "pole_rate: -1.0",
     "controller.error_dynamics.pole_rate: must be > 0, got -1",
     "error dynamics (s + a)^n with a < 0: the gains kappa would not be Hurwitz",
     where="pole_rate: -1.0")
tune("tune_q_not_positive_definite", "P/Q not positive definite",
     "lyapunov_q: [[10.0, 0.0], [0.0, 10.0]]", "lyapunov_q: [[10.0, 0.0], [0.0, -1.0]]",
     "controller.lyapunov_q: smallest eigenvalue",
     "Q with a negative eigenvalue: the Lyapunov certificate needs Q > 0",
     where="lyapunov_q:")
tune("tune_q_not_symmetric", "P/Q not positive definite",
     "lyapunov_q: [[10.0, 0.0], [0.0, 10.0]]", "lyapunov_q: [[10.0, 1.0], [0.0, 10.0]]",
     "controller.lyapunov_q: Q must be symmetric",
     "an asymmetric Q",
     where="lyapunov_q:")
tune("tune_huge_sets", "huge sizes", "{min: -50.0, max: 50.0, sets: 2}",
     "{min: -50.0, max: 50.0, sets: 100000}",
     "controller.memberships.inputs[2].sets: must lie in [1, 64]",
     "10^5 fuzzy sets on one input",
     where="sets: 100000")
tune("tune_huge_evaluations", "huge sizes", "max_evaluations: 2", "max_evaluations: 1000000000",
     "tuning.max_evaluations: must lie in [1, 1000000]",
     "a billion optimiser evaluations",
     where="max_evaluations: 1000000000")
tune("tune_huge_duration", "huge sizes", "duration: 0.05", "duration: 1.0e9",
     "scenario.duration: more than 1e9 plant steps",
     "a simulation of 10^13 plant steps",
     where="duration: 1.0e9")
tune("tune_sample_time_not_multiple", "range", "sample_time: 1.0e-4", "sample_time: 3.0e-5",
     "controller.sample_time: must be an integer multiple of plant_step",
     "a controller period that is not a whole number of plant steps",
     where="sample_time: 3.0e-5")
tune("tune_unknown_algorithm", "range", "algorithm: LN_BOBYQA", "algorithm: LD_LBFGS",
     "tuning.algorithm: 'LD_LBFGS' is not a derivative-free NLopt algorithm",
     "a gradient-based optimiser (the cost has no gradient)",
     where="algorithm: LD_LBFGS")

# --- afc tune configs of the schemes frozen as given (base/<scheme>_tune.yaml) ----------------


def scheme_tune(name, category, scheme, find, replace, message, description, **kw):
    add(name, category, name + ".yaml", edit_text(SCHEME_TUNE[scheme], find, replace),
        "tune {input} --out {out}", message, description, **kw)


scheme_tune("scheme_tune_pc_given", "computed field", "observer_it2_fnn",
            "  lyapunov_q: {controller: 1.0, observer: 1.0}\n",
            "  lyapunov_q: {controller: 1.0, observer: 1.0}\n  Pc: [[1.0, 0.0], [0.0, 1.0]]\n",
            "controller.Pc: is computed by afc from kc and lyapunov_q.controller",
            "observer_it2_fnn's Pc written in the config: afc solves it from kc and Q_c",
            where="Pc: [[1.0")
scheme_tune("scheme_tune_theta_wrong_size", "dimension", "mimo_regularised_fuzzy",
            "theta_f0: 0.0", "theta_f0: [0.0, 0.0, 0.0]",
            "controller.theta_f0: expected one number, one row of 2 numbers (every rule's row) "
            "or 81 rows of 2",
            "an initial weight row of 3 for a plant with 2 outputs",
            where="theta_f0: [0.0")
scheme_tune("scheme_tune_plant_mismatch", "plant and scheme", "mimo_regularised_fuzzy",
            "scheme: mimo_regularised_fuzzy", "scheme: hinf_tracking",
            "plant: hinf_tracking controls x = [theta, theta', psi] with one input; this plant "
            "has 4 states and 2 inputs",
            "hinf_tracking's fixed state layout on the two-link arm",
            where="plant:")
scheme_tune("scheme_tune_unknown_key", "unknown or missing key", "mimo_regularised_fuzzy",
            "  eta_0:", "  eta_00: 0.2\n  eta_0:",
            "controller.eta_00: unknown key",
            "a misspelt key of the frozen file's controller object",
            where="eta_00:")
scheme_tune("scheme_tune_gradient_algorithm", "range", "mimo_regularised_fuzzy",
            "algorithm: LN_BOBYQA", "algorithm: ipopt",
            "tuning.algorithm: ipopt needs the exact gradient of the simulated cost, which afc "
            "computes for gp_robust_fnn only",
            "ipopt's exact gradient for a scheme that has none (ipopt_fd is named instead)",
            where="algorithm: ipopt")
scheme_tune("scheme_tune_least_squares_with_cases", "range", "mimo_regularised_fuzzy",
            "algorithm: LN_BOBYQA\n", "algorithm: ceres_lm\n"
            "  scenarios: {cases: [{name: heavy, plant: {me: 2.4}}]}\n",
            "tuning.algorithm: ceres_lm fits the nominal case's error series; it does not price "
            "tuning.scenarios",
            "ceres_lm (one run's error series) with a scenario set to price",
            where="algorithm: ceres_lm")

# --- Frozen files (base/*.afc.json) for afc verify / simulate / export -------------------------

GP_TEXT = dump(FROZEN[GP], indent=2) + "\n"
frozen_text("frozen_empty_file", "truncated", "",
            "not valid JSON",
            "an empty parameter file")
frozen_text("frozen_truncated", "truncated", GP_TEXT[:len(GP_TEXT) // 2],
            "not valid JSON",
            "the first half of a valid file (an interrupted copy)")
frozen_text("frozen_not_an_object", "wrong type", "[1, 2, 3]\n",
            "expected a JSON object",
            "valid JSON but not a frozen file")
frozen_text("frozen_nan_literal", "NaN/Inf",
            first(GP_TEXT, '"learning_rate": 10.0', '"learning_rate": NaN'),
            "not valid JSON",
            "a NaN token (Python's json writes one; JSON has none)")
frozen_text("frozen_inf_literal", "NaN/Inf",
            first(GP_TEXT, '"learning_rate": 10.0', '"learning_rate": 1e999'),
            "not valid JSON: [json.exception.out_of_range.406] number overflow parsing '1e999'",
            "a number too large for a double (an infinity written as a literal)")
frozen("frozen_checksum_mismatch", "checksum", GP,
       setter("controller", "adaptation", "learning_rate", Num("11.0")),
       "checksum: mismatch: the file states sha256:",
       "one digit of the learning rate changed after freezing", seal=False)
frozen("frozen_checksum_missing", "checksum", GP, deleter("checksum"),
       "checksum: missing",
       "the checksum line removed", seal=False)
frozen("frozen_checksum_wrong_type", "checksum", GP, setter("checksum", Num("0")),
       "checksum: expected a string, got a number",
       "a number where the sha256 string belongs", seal=False)
frozen("frozen_wrong_format", "format and version", GP, setter("format", "afc-tune"),
       "format: expected \"afc-params\"",
       "a file of another afc format")
frozen("frozen_future_version", "format and version", GP, setter("version", Num("2")),
       "version: version 2 is not supported (this afc reads version 1)",
       "a file from a newer afc")
frozen("frozen_version_string", "wrong type", GP, setter("version", "1"),
       "version: expected an integer, got a string",
       "the version quoted")
frozen("frozen_unknown_scheme", "unknown scheme", GP, setter("scheme", "gp_robust_fnx"),
       "scheme: unknown scheme 'gp_robust_fnx' (known: gp_robust_fnn, mimo_regularised_fuzzy, "
       "observer_it2_fnn, hybrid_petri_fnn, hinf_tracking)",
       "a misspelt scheme name")
frozen("frozen_unknown_key", "unknown or missing key", GP, setter("comment", "tuned by hand"),
       "comment: unknown key (expected one of:",
       "an extra top-level key")
frozen("frozen_missing_key", "unknown or missing key", GP, deleter("controller", "robust"),
       "controller.robust: missing",
       "the robust-term section removed")
frozen("frozen_wrong_type_string", "wrong type", GP,
       setter("controller", "adaptation", "zeta", "2.0"),
       "controller.adaptation.zeta: expected a number, got a string",
       "zeta quoted")
frozen("frozen_wrong_type_boolean", "wrong type", GP,
       setter("controller", "adaptation", "clip_to_outer_radius", Num("1")),
       "controller.adaptation.clip_to_outer_radius: expected true or false, got a number",
       "1 for true")
frozen("frozen_wrong_size_kappa", "wrong dimensions", GP,
       lambda d: d["controller"]["kappa"].append(Num("1.0")),
       "controller.kappa: expected 2 numbers, got 3",
       "three gains for a second-order controller")
frozen("frozen_wrong_size_p", "wrong dimensions", GP,
       lambda d: d["controller"]["P"].append([Num("0.0"), Num("0.0")]),
       "controller.P: expected 2 rows, got 3",
       "P with an extra row")
frozen("frozen_wrong_size_consequents", "wrong dimensions", GP,
       lambda d: d["controller"]["initial_consequents"].pop(),
       "controller.initial_consequents: expected 8 rows, got 7",
       "one rule's consequents missing (2 x 2 x 2 = 8 rules)")
frozen("frozen_ragged_consequents", "wrong dimensions", GP,
       lambda d: d["controller"]["initial_consequents"][3].pop(),
       "controller.initial_consequents[3]: expected 4 columns like row 0",
       "one consequent row short")
frozen("frozen_wrong_rule_count", "wrong dimensions", GP,
       setter("dimensions", "rules", Num("9")),
       "dimensions.rules: does not match the product of the fuzzy-set counts",
       "the stated rule count disagrees with the memberships")
frozen("frozen_widths_per_centre", "wrong dimensions", GP,
       lambda d: d["controller"]["memberships"]["inputs"][1]["widths"].pop(),
       "controller.memberships.inputs[1].widths: expected 2 widths, one per centre",
       "a width missing")
frozen("frozen_null_value", "NaN/Inf", GP,
       setter("controller", "adaptation", "learning_rate", None),
       "controller.adaptation.learning_rate: missing: the value is null (JSON cannot hold NaN or "
       "infinity",
       "null, which nlohmann_json writes for a NaN")
frozen("frozen_null_in_matrix", "NaN/Inf", GP,
       lambda d: d["controller"]["P"][1].__setitem__(0, None),
       "controller.P[1][0]: expected a finite number, got null",
       "a NaN entry of P (written as null)")
frozen("frozen_negative_width", "negative widths", GP,
       lambda d: d["controller"]["memberships"]["inputs"][0]["widths"].__setitem__(
           1, neg(d["controller"]["memberships"]["inputs"][0]["widths"][1])),
       "controller.memberships.inputs[0].widths[1]: must be > 0",
       "a Gaussian of negative width")
frozen("frozen_negative_radius", "negative widths", GP,
       lambda d: d["controller"]["adaptation"]["radii"].__setitem__(3, Num("-15.0")),
       "controller.adaptation.radii[3]: must be > 0",
       "a negative projection radius m_theta")
frozen("frozen_zeta_above", "zeta outside [1, 2]", GP,
       setter("controller", "adaptation", "zeta", Num("2.5")),
       "controller.adaptation.zeta: must lie in [1, 2]",
       "zeta above 2")
frozen("frozen_zeta_below", "zeta outside [1, 2]", GP,
       setter("controller", "adaptation", "zeta", Num("0.5")),
       "controller.adaptation.zeta: must lie in [1, 2]",
       "zeta below 1")
frozen("frozen_p_not_positive_definite", "P/Q not positive definite", GP,
       lambda d: d["controller"].__setitem__(
           "P", [[neg(x) for x in row] for row in d["controller"]["P"]]),
       "controller.P: is not positive definite",
       "P negated: symmetric but negative definite")
frozen("frozen_p_not_symmetric", "P/Q not positive definite", GP,
       lambda d: d["controller"]["P"][0].__setitem__(1, Num("9.0")),
       "controller.P: is not symmetric",
       "P_12 != P_21")
frozen("frozen_p_wrong_solution", "P/Q not positive definite", GP,
       lambda d: d["controller"]["P"][0].__setitem__(0, Num("30.0")),
       "controller.P: does not solve Lambda^T P + P Lambda + Q = 0 for the stored kappa and Q",
       "P still positive definite but no longer the Lyapunov solution")
frozen("frozen_q_not_positive_definite", "P/Q not positive definite", GP,
       lambda d: d["controller"]["Q"][1].__setitem__(1, Num("-10.0")),
       "controller.Q: must be symmetric positive definite",
       "Q with a negative eigenvalue")
frozen("frozen_non_hurwitz_kappa", "non-Hurwitz gains", GP,
       lambda d: d["controller"].__setitem__("kappa", [neg(x) for x in d["controller"]["kappa"]]),
       "controller.P: does not solve Lambda^T P + P Lambda + Q = 0 for the stored kappa and Q",
       "kappa negated (Lambda not Hurwitz): no positive definite P can solve the equation")
frozen("frozen_certificate_not_hurwitz", "non-Hurwitz gains", GP,
       setter("certificate", "lambda_max_real_part", Num("0.5")),
       "certificate.lambda_max_real_part: states 0.5 but the stored parameters give -1",
       "the certificate itself states an unstable Lambda")
frozen("frozen_certificate_stale", "range", GP,
       setter("certificate", "p_min_eigenvalue", Num("1000.0")),
       "certificate.p_min_eigenvalue: states 1000 but the stored parameters give 2.92893",
       "a gp_robust_fnn certificate whose stated lambda_min(P) is not P's")
frozen("frozen_huge_order", "huge sizes", GP, setter("dimensions", "order", Num("1000000")),
       "dimensions.order: must lie in [1, 64]",
       "a million-state controller")
frozen("frozen_huge_rule_grid", "huge sizes", HY,
       lambda d: (d["dimensions"].__setitem__("order", Num("8")),
                  d["controller"]["memberships"].__setitem__(
                      "inputs", [{"centres": [Num(str(k) + ".0") for k in range(8)],
                                  "widths": [Num("1.0")] * 8} for _ in range(8)])),
       "controller.memberships.inputs: the grid has more than 10^7 rules",
       "8 inputs x 8 sets = 16.8 million rules, refused before anything is sized by it")
frozen("hybrid_non_hurwitz_kc", "non-Hurwitz gains", HY,
       setter("controller", "kc", [Num("-144.0"), Num("24.0")]),
       "controller.kc: companion(kc) is not Hurwitz",
       "controller gains with a right-half-plane root")
frozen("hybrid_non_hurwitz_ko", "non-Hurwitz gains", HY,
       setter("controller", "ko", [Num("60.0"), Num("-900.0")]),
       "controller.ko: the observer matrix A - ko C^T is not Hurwitz",
       "observer gains with a right-half-plane root")
frozen("hybrid_band_zeta_above", "zeta outside [1, 2]", HY,
       setter("controller", "band_f", "zeta", Num("2.5")),
       "controller.band_f.zeta: must lie in [1, 2], got 2.5",
       "an improved-projection band with zeta above 2")
frozen("hybrid_negative_band_radius", "negative widths", HY,
       setter("controller", "band_g", "radius", Num("-20.0")),
       "controller.band_g.radius: must be > 0, got -20",
       "a negative projection radius")
frozen("hybrid_theta_outside_band", "range", HY,
       lambda d: d["controller"]["theta_f0"][0].__setitem__(0, Num("100.0")),
       "controller.theta_f0: column 0 has norm 100 > zeta * radius = 75 of band_f",
       "an initial consequent outside its projection ball")
frozen("hybrid_certificate_disagrees", "range", HY,
       setter("certificate", "controller_max_real_part", Num("-1.0")),
       "certificate.controller_max_real_part: states -1 but the stored parameters give -12",
       "a stated spectral abscissa that the gains do not give")
frozen("observer_pc_not_positive_definite", "P/Q not positive definite", OB,
       lambda d: d["controller"].__setitem__(
           "Pc", [[neg(x) for x in row] for row in d["controller"]["Pc"]]),
       "controller.Pc: is not positive definite",
       "the controller Lyapunov matrix negated")
frozen("observer_weight_outside_box", "range", OB,
       lambda d: d["controller"]["channels"][0]["theta_f0"].__setitem__(0, Num("150.0")),
       "controller.channels[0].theta_f0[0]: weight must lie in [-100, 100], got 150 (the "
       "projection box)",
       "an initial weight outside the box [-W, W]")
frozen("observer_q_outside_unit_interval", "range", OB,
       lambda d: d["controller"]["channels"][1]["theta_g0"].__setitem__(9, Num("1.5")),
       "controller.channels[1].theta_g0[9]: q must lie in [0, 1], got 1.5",
       "a type-reduction weight q above 1")
frozen("observer_g_box_empty", "range", OB,
       setter("controller", "weight_g_max", Num("0.2")),
       "controller.weight_g_max: must be >= weight_g_min = 0.3, got 0.2",
       "an empty box [g_min, g_max] for the g weights")
frozen("observer_input_index", "wrong dimensions", OB,
       lambda d: d["controller"]["channels"][0]["f_inputs"].__setitem__(4, Num("6")),
       "controller.channels[0].f_inputs[4]: must index z = [x_hat (p n), u_prev (p)], i.e. lie in "
       "[0, 5]",
       "a fuzzy input that indexes past the signal vector")
frozen("export_bad_name", "range", GP, lambda d: None,
       "--name: header name must be a C++ identifier",
       "a generated function name that is not a C++ identifier",
       command="export {input} --out {out} --name 9lives")
frozen("export_unknown_format", "range", GP, lambda d: None,
       "--format: unknown format 'python' (known: cpp-header, ",
       "an export format afc does not have",
       command="export {input} --format python --out {out}")
frozen("export_corrupted", "checksum", GP,
       setter("controller", "adaptation", "zeta", Num("1.9")),
       "checksum: mismatch",
       "a corrupted file is not exported", seal=False,
       command="export {input} --out {out}")
frozen("simulate_corrupted", "checksum", GP,
       setter("controller", "robust", "switching_gain", Num("2.0")),
       "checksum: mismatch",
       "a corrupted file is not replayed (and no trace is written)", seal=False,
       command="simulate {input} --trace {out}")
frozen("simulate_other_scheme", "unknown scheme", OB, lambda d: None,
       "scenario: this observer_it2_fnn file names no seed example (scenario.example) and "
       "carries no plant and simulation to replay on",
       "a valid observer_it2_fnn file without a scenario given to simulate",
       command="simulate {input} --trace {out}")
frozen("simulate_bad_scenario", "range", GP,
       setter("scenario", "simulation", "duration", Num("-1.0")),
       "scenario.simulation.duration: must be > 0, got -1",
       "the carried scenario has a negative duration",
       command="simulate {input} --trace {out}")
frozen("simulate_huge_scenario", "huge sizes", GP,
       setter("scenario", "simulation", "duration", Num("1000000000.0")),
       "scenario.simulation: duration: more than 1e9 plant steps",
       "the carried scenario would take 10^13 plant steps",
       command="simulate {input} --trace {out}")

# --- Problem files for afc solve ----------------------------------------------------------------

problem("solve_empty_file", "truncated", "lyap", "",
        "not valid JSON",
        "an empty problem file")
problem("solve_truncated", "truncated", "care", json.dumps(CARE)[:25],
        "not valid JSON",
        "a problem file cut off inside A")
problem("solve_not_an_object", "wrong type", "lyap", "[[0, 1], [-2, -3]]\n",
        "expected a JSON object with the matrices",
        "a bare matrix instead of {\"A\": ..., \"Q\": ...}")
problem("solve_unknown_equation", "unknown scheme", "lyapunov",
        {"A": [[0, 1], [-2, -3]], "Q": [[1, 0], [0, 1]]},
        "unknown equation 'lyapunov' (expected lyap, dlyap, care or dare)",
        "an equation name afc does not know")
problem("solve_unknown_key", "unknown or missing key", "lyap",
        {"A": [[0, 1], [-2, -3]], "Q": [[1, 0], [0, 1]], "B": [[0], [1]]},
        "B: unknown key (expected one of: A, Q)",
        "B given to a Lyapunov equation (it has none)")
problem("solve_missing_matrix", "unknown or missing key", "dare",
        {"A": [[0, 1], [-2, -3]], "B": [[0], [1]], "Q": [[1, 0], [0, 1]]},
        "R: missing",
        "the input weight R of a DARE left out")
problem("solve_wrong_type", "wrong type", "lyap", {"A": "identity", "Q": [[1]]},
        "A: expected a list, got a string",
        "a word where a matrix belongs")
problem("solve_not_square", "wrong dimensions", "lyap",
        {"A": [[0, 1, 0], [-2, -3, 0]], "Q": [[1, 0], [0, 1]]},
        "A: must be square (got 2x3)",
        "a non-square A")
problem("solve_ragged_rows", "wrong dimensions", "lyap",
        {"A": [[0, 1], [-2]], "Q": [[1, 0], [0, 1]]},
        "A[1]: expected 2 columns like row 0",
        "rows of different lengths")
problem("solve_wrong_size_q", "wrong dimensions", "dlyap",
        {"A": [[0.5, 0], [0, 0.5]], "Q": [[1, 0, 0], [0, 1, 0], [0, 0, 1]]},
        "Q: expected 2 rows, got 3",
        "Q larger than A")
problem("solve_wrong_size_b", "wrong dimensions", "dare",
        {"A": [[0.5, 0], [0, 0.5]], "B": [[0], [1], [0]], "Q": [[1, 0], [0, 1]], "R": [[1]]},
        "B: expected 2 rows, got 3",
        "B with more rows than A")
problem("solve_empty_matrix", "wrong dimensions", "lyap", {"A": [], "Q": []},
        "A: expected a non-empty list of rows",
        "an empty A")
problem("solve_null_entry", "NaN/Inf", "lyap",
        '{"A": [[0, 1], [null, -3]], "Q": [[1, 0], [0, 1]]}\n',
        "A[1][0]: expected a finite number, got null",
        "a NaN entry of A, as nlohmann_json writes it")
problem("solve_nan_literal", "NaN/Inf", "lyap",
        '{"A": [[0, 1], [NaN, -3]], "Q": [[1, 0], [0, 1]]}\n',
        "not valid JSON",
        "a NaN token, as Python's json writes it")
problem("solve_inf_literal", "NaN/Inf", "lyap",
        '{"A": [[0, 1], [1e999, -3]], "Q": [[1, 0], [0, 1]]}\n',
        "not valid JSON: [json.exception.out_of_range.406] number overflow parsing '1e999'",
        "a number too large for a double")
problem("solve_q_not_symmetric", "P/Q not positive definite", "lyap",
        {"A": [[0, 1], [-2, -3]], "Q": [[1, 0.5], [0, 1]]},
        "Q: must be symmetric",
        "an asymmetric right-hand side")
problem("solve_r_not_positive_definite", "P/Q not positive definite", "care",
        dict(CARE, R=[[-1]]),
        "R: must be positive definite",
        "a negative input weight R")
problem("solve_g_and_b", "unknown or missing key", "care",
        dict(CARE, G=[[0, 0], [0, 1]]),
        "G: give either G or B and R, not both",
        "both forms of the quadratic term")

# --- afc reproduce configs ----------------------------------------------------------------------

reproduce("reproduce_wrong_format", "format and version", "format: afc-reproduce",
          "format: afc-tune",
          "format: must be 'afc-reproduce'",
          "a tune config's format line",
     where="format: afc-tune")
reproduce("reproduce_future_version", "format and version", "version: 1", "version: 2",
          "version: unsupported version (this afc reads version 1)",
          "a reproduction config from a newer afc",
     where="version: 2")
reproduce("reproduce_unknown_reproduction", "unknown scheme",
          "reproduction: seed000_parameter_drift", "reproduction: seed000_parameter_drfit",
          "reproduction: ",
          "a misspelt reproduction name",
     where="reproduction: seed000_parameter_drfit")
reproduce("reproduce_unknown_option", "unknown or missing key", "  radius: 1.5",
          "  raduis: 1.5",
          "options.raduis: unknown key (expected one of: duration, radius, zeta)",
          "a misspelt option",
     where="raduis: 1.5")
reproduce("reproduce_zeta_above", "zeta outside [1, 2]", "zeta: 1.0", "zeta: 2.5",
          "options.zeta: must lie in [1, 2]",
          "the drift example's projection band with zeta above 2",
     where="zeta: 2.5")
reproduce("reproduce_negative_radius", "negative widths", "radius: 1.5", "radius: -1.5",
          "options.radius: must be > 0, got -1.5",
          "a negative projection radius m_a",
     where="radius: -1.5")
reproduce("reproduce_huge_duration", "huge sizes", "duration: 10.0", "duration: 1.0e300",
          "options.duration: must be at most 100000 s",
          "a 10^300-second run",
     where="duration: 1.0e300")


# --- Write ------------------------------------------------------------------------------------


def main():
    os.makedirs(CASES_DIR, exist_ok=True)
    wanted = set()
    for case, text in CASES:
        wanted.add(case["file"])
        with open(os.path.join(CASES_DIR, case["file"]), "w", encoding="utf-8") as f:
            f.write(text)
    for stale in set(os.listdir(CASES_DIR)) - wanted:
        os.remove(os.path.join(CASES_DIR, stale))
    catalogue = {
        "format": "afc-bad-input-catalogue",
        "version": 1,
        "generated_by": "tests/bad_input/make_cases.py (edit there, then rerun it)",
        "usage": "each case: afc ARGS with {input} = a scratch copy of cases/FILE and {out} = a "
                 "path in the same scratch directory; expect EXIT_CODE, stderr "
                 "'error: <input>: ...' (or 'error: <input>:LINE:COLUMN: ...' when the case "
                 "states LINE and COLUMN) containing MESSAGE, and no file left behind",
        "cases": [case for case, _ in CASES],
    }
    with open(os.path.join(HERE, "catalogue.json"), "w", encoding="utf-8") as f:
        f.write(json.dumps(catalogue, indent=2, ensure_ascii=False) + "\n")
    print("wrote %d cases to %s" % (len(CASES), CASES_DIR))


if __name__ == "__main__":
    main()
