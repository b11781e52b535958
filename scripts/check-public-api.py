#!/usr/bin/env python3
"""Lists the public declarations whose signature names a type of dirfield's internal namespaces.

Reads Doxygen's XML output (the API reference's own view of the public headers): every documented
function, type, variable and class outside `internal` namespaces, with its type, arguments, template
parameters and base classes. Exits 1 if any of them names `internal::`.
  scripts/check-public-api.py build/doc/xml
"""
import glob
import os
import sys
import xml.etree.ElementTree as ET


def text(element):
    return "".join(element.itertext()) if element is not None else ""


def signature(node):
    parts = [text(node.find(tag)) for tag in ("type", "argsstring", "templateparamlist")]
    parts += [text(base) for base in node.findall("basecompoundref")]
    return " ".join(parts)


def main(folder):
    files = glob.glob(os.path.join(folder, "*.xml"))
    if not files:
        sys.exit(f"check-public-api.py: no Doxygen XML in {folder}")
    found = []
    for path in sorted(files):
        root = ET.parse(path).getroot()
        for compound in root.iter("compounddef"):
            name = text(compound.find("compoundname"))
            if "internal" in name.split("::") or compound.get("prot") == "private":
                continue
            if "internal::" in signature(compound):
                found.append((compound, name))
            for member in compound.iter("memberdef"):
                if member.get("prot") == "private":
                    continue
                if "internal::" in signature(member):
                    found.append((member, text(member.find("definition")) + text(member.find("argsstring"))))
    for node, what in found:
        location = node.find("location")
        where = f"{location.get('file')}:{location.get('line')}" if location is not None else "?"
        print(f"{where}: public declaration names internal:: {what}")
    if found:
        sys.exit(1)
    print("check-public-api.py: no public declaration names internal::")


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else "build/doc/xml")
