#!/usr/bin/env python3
"""Validates Gradescope results.json files against gradescope-results.schema.json.

usage: validate_results.py FILE...

One line per file: "FILE: valid" or "FILE: invalid: <where>: <why>" (the most telling
error), or "FILE: not JSON: ...". Exit 0 when every file is valid, 1 when any is not,
2 for a usage error or a missing jsonschema module.
"""
import json
import os
import sys

SCHEMA = os.path.join(os.path.dirname(os.path.abspath(__file__)), "gradescope-results.schema.json")


def where(error):
    """The JSON pointer of the failing value ("" is the document itself)."""
    return "/" + "/".join(str(p) for p in error.absolute_path)


def check(path, validator, best_match):
    """The line for one file, and whether it is valid."""
    try:
        with open(path, encoding="utf-8") as f:
            document = json.load(f)
    except OSError as e:
        return f"{path}: cannot read: {e.strerror}", False
    except ValueError as e:
        return f"{path}: not JSON: {e}", False
    error = best_match(validator.iter_errors(document))
    if error is None:
        return f"{path}: valid", True
    return f"{path}: invalid: {where(error)}: {error.message}", False


def main(argv):
    if len(argv) < 2 or argv[1] in ("-h", "--help"):
        print("usage: validate_results.py FILE...", file=sys.stderr)
        return 2
    try:
        import jsonschema
    except ImportError:
        print("validate_results.py: the python3 jsonschema module is missing "
              "(apt-get install python3-jsonschema)", file=sys.stderr)
        return 2
    with open(SCHEMA, encoding="utf-8") as f:
        schema = json.load(f)
    cls = jsonschema.validators.validator_for(schema)
    cls.check_schema(schema)
    validator = cls(schema)
    all_valid = True
    for path in argv[1:]:
        line, valid = check(path, validator, jsonschema.exceptions.best_match)
        print(line)
        all_valid = all_valid and valid
    return 0 if all_valid else 1


if __name__ == "__main__":
    sys.exit(main(sys.argv))
