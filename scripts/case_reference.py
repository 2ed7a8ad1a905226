#!/usr/bin/python3
# SPDX-License-Identifier: MIT
"""Writes docs/case-reference.md from schema/case.schema.json and schema/study.schema.json:
every key of a case and of a study with its type, default, range and meaning. The schemas are
kept in step with the C++ parsers by tests, so the page is as true as they are.

Usage: scripts/case_reference.py [--check]
--check writes nothing and fails, with a diff, when the page differs from what the schemas give.
"""
import argparse
import difflib
import json
import os
import sys

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), ".."))
PAGE = os.path.join(ROOT, "docs", "case-reference.md")


def code(value):
    return "`" + json.dumps(value) + "`"


def cell(text):
    """Table cell text: a pipe would end the cell."""
    return text.replace("|", "\\|").replace("\n", " ")


def type_of(node):
    if "const" in node:
        return type(node["const"]).__name__.replace("str", "string")
    types = node.get("type")
    if types is None:
        return "any"
    return " or ".join(types) if isinstance(types, list) else types


def bounds(node):
    """`0 to 20`, `> 0`, `>= 2, < 1` ...: the numeric limits of one schema node."""
    low, high = node.get("minimum"), node.get("maximum")
    if low is not None and high is not None:
        return [f"{json.dumps(low)} to {json.dumps(high)}"]
    parts = []
    for key, sign in (("minimum", ">="), ("exclusiveMinimum", ">"), ("maximum", "<="),
                      ("exclusiveMaximum", "<")):
        if key in node:
            parts.append(f"{sign} {json.dumps(node[key])}")
    return parts


def range_of(node):
    if "enum" in node:
        return ", ".join(code(v) for v in node["enum"])
    if "const" in node:
        return code(node["const"])
    parts = bounds(node)
    for alternative in node.get("anyOf", []):
        if "const" in alternative:
            parts.append(code(alternative["const"]))
        elif bounds(alternative):
            parts.extend(bounds(alternative))
    if "prefixItems" in node:
        parts.append("[" + ", ".join(" ".join(bounds(i)) for i in node["prefixItems"]) + "]")
    low, high = node.get("minItems"), node.get("maxItems")
    if low is not None and low == high:
        parts.append(f"{low} items")
    elif high is not None:
        parts.append(f"{low or 0} to {high} items")
    elif low:
        parts.append(f"at least {low} item" + ("s" if low > 1 else ""))
    items = node.get("items")
    if isinstance(items, dict) and bounds(items):
        parts.append("each " + ", ".join(bounds(items)))
    if node.get("minLength"):
        parts.append(f"at least {node['minLength']} character")
    if node.get("uniqueItems"):
        parts.append("no repeats")
    return ", ".join(p for p in parts if p) or ""


class Schema:
    """One schema file with its $refs resolved within it (or in case.schema.json)."""

    def __init__(self, name, schemas):
        self.name = name
        self.schemas = schemas

    def resolve(self, node):
        ref = node.get("$ref")
        if ref is None:
            return node
        target, _, pointer = ref.partition("#")
        doc = self.schemas[target or self.name]
        for part in filter(None, pointer.split("/")):
            doc = doc[part]
        # The referring node's own keys (description, default) take precedence.
        merged = dict(doc)
        merged.update({k: v for k, v in node.items() if k != "$ref"})
        return merged

    def rows(self, node, path, required=()):
        """(path, node, required) for every key below `node`, depth first, in schema order."""
        for key, child in node.get("properties", {}).items():
            child_path = f"{path}.{key}" if path else key
            yield child_path, child, key in required
            target = self.resolve(child)
            if target.get("$ref") or child.get("$ref", "").endswith(".json"):
                continue  # another document: its keys have their own section
            if "properties" in target:
                yield from self.rows(target, child_path, target.get("required", ()))
            items = target.get("items")
            if isinstance(items, dict):
                items = self.resolve(items)
                if "properties" in items:
                    yield from self.rows(items, child_path + "[]", items.get("required", ()))


def meaning(schema, child):
    text = child.get("description", "")
    if child.get("$ref", "").startswith("#/$defs/"):
        # What the referred definition says of itself, after what this key says.
        own = schema.resolve({"$ref": child["$ref"]}).get("description", "")
        text = (text + " " + own).strip() if own != text else text
    ref = child.get("$ref") or next(
        (a["$ref"] for a in child.get("anyOf", []) if "$ref" in a), None)
    if ref and ref.startswith("#/properties/"):
        text += " Keys as `" + ref[len("#/properties/"):].replace("/properties/", ".") + "`."
    return text


def table(schema, node, path, required=()):
    lines = ["| key | type | default | range | meaning |", "|---|---|---|---|---|"]
    for key_path, child, is_required in schema.rows(node, path, required):
        target = schema.resolve(child)
        default = "required" if is_required else (code(target["default"])
                                                  if "default" in target else "")
        lines.append("| " + " | ".join(cell(c) for c in (
            f"`{key_path}`", type_of(target), default, range_of(target),
            meaning(schema, child))) + " |")
    return lines


def page(case, study):
    schemas = {"case.schema.json": case, "study.schema.json": study}
    case_schema = Schema("case.schema.json", schemas)
    study_schema = Schema("study.schema.json", schemas)
    out = ["# Case and study reference", "",
           "Generated by `scripts/case_reference.py` from `schema/case.schema.json` and "
           "`schema/study.schema.json`; edit the schemas, not this page (the test "
           "`docs.case_reference_current` fails when the two differ). How to use cases and "
           "studies: [the user guide](user-guide.md).", "",
           "## Case", "", case["description"], ""]
    for key, section in case["properties"].items():
        out += [f"### `{key}`", "", section.get("description", ""), ""]
        if "properties" in section:
            out += table(case_schema, section, key)
        else:
            out += table(case_schema, {"properties": {key: section}}, "")
        out.append("")
    out += ["## Study", "", study["description"], ""]
    top = {"properties": {k: v for k, v in study["properties"].items() if k != "method"}}
    out += table(study_schema, top, "", study["required"])
    out += ["", "`method`: " + study["properties"]["method"]["description"] + " One of:", ""]
    for ref in study["properties"]["method"]["oneOf"]:
        method = study_schema.resolve(ref)
        kind = method["properties"]["type"]["const"]
        out += [f"### method `{kind}`", "", method["description"], ""]
        out += table(study_schema, method, "method", method["required"])
        out.append("")
    return "\n".join(out).rstrip("\n") + "\n"


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--check", action="store_true")
    args = parser.parse_args()
    with open(os.path.join(ROOT, "schema", "case.schema.json")) as f:
        case = json.load(f)
    with open(os.path.join(ROOT, "schema", "study.schema.json")) as f:
        study = json.load(f)
    text = page(case, study)
    if not args.check:
        with open(PAGE, "w") as f:
            f.write(text)
        return
    current = open(PAGE).read() if os.path.exists(PAGE) else ""
    if current != text:
        sys.stdout.writelines(difflib.unified_diff(
            current.splitlines(True), text.splitlines(True), PAGE, "from the schemas"))
        sys.exit("docs/case-reference.md is not what the schemas give: "
                 "run scripts/case_reference.py")


if __name__ == "__main__":
    main()
