"""Uniform scaling of a URDF document: lengths by ``s``, masses by ``k``.

Every ``origin/@xyz``, mesh ``@scale``, ``box/@size``, ``cylinder/@radius,@length`` and
``sphere/@radius`` is multiplied by ``s``; ``mass/@value`` by ``k``; inertia entries by
``k s^2`` (inertia about the link's centre of mass scales as mass x length^2). Revolute
joint limits are angles and stay; prismatic limits are lengths and are scaled.
"""

from __future__ import annotations

import xml.etree.ElementTree as ET


def _scale_attr(el: ET.Element, attr: str, factor: float) -> None:
    if attr in el.attrib:
        el.set(attr, " ".join(repr(float(v) * factor) for v in el.get(attr).split()))


def scale_urdf(text: str, length: float, mass: float) -> str:
    """The URDF ``text`` scaled by ``length`` (s) and ``mass`` (k) factors."""
    if not (length > 0 and mass > 0):
        raise ValueError(f"scale factors must be > 0, got length={length}, mass={mass}")
    root = ET.fromstring(text)
    for origin in root.iter("origin"):
        _scale_attr(origin, "xyz", length)
    for mesh in root.iter("mesh"):
        if "scale" not in mesh.attrib:
            mesh.set("scale", "1 1 1")
        _scale_attr(mesh, "scale", length)
    for b in root.iter("box"):
        _scale_attr(b, "size", length)
    for c in root.iter("cylinder"):
        _scale_attr(c, "radius", length)
        _scale_attr(c, "length", length)
    for s in root.iter("sphere"):
        _scale_attr(s, "radius", length)
    for m in root.iter("mass"):
        _scale_attr(m, "value", mass)
    for inertia in root.iter("inertia"):
        for key in ("ixx", "ixy", "ixz", "iyy", "iyz", "izz"):
            _scale_attr(inertia, key, mass * length**2)
    for joint in root.iter("joint"):
        if joint.get("type") == "prismatic":
            for limit in joint.iter("limit"):
                _scale_attr(limit, "lower", length)
                _scale_attr(limit, "upper", length)
    return ET.tostring(root, encoding="unicode")
