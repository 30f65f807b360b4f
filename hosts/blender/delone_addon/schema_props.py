# Blender properties from an operation's JSON Schema: types, defaults, limits (hard limits
# from minimum/maximum, soft limits from x-soft-minimum/maximum when a schema gives them),
# enums, and titles and descriptions as labels and tooltips.
import bpy

# Blender property names must be identifiers; schema keys already are.


def property_for(key, prop):
    kind = prop.get("type")
    name = prop.get("title", key.replace("_", " ").capitalize())
    description = prop.get("description", "")
    default = prop.get("default")
    if "enum" in prop:
        items = [(str(v), str(v), description) for v in prop["enum"]]
        return bpy.props.EnumProperty(name=name, description=description, items=items,
                                      default=str(default) if default is not None else items[0][0])
    if kind == "integer":
        kw = {}
        lo = prop.get("minimum", prop.get("exclusiveMinimum"))
        hi = prop.get("maximum", prop.get("exclusiveMaximum"))
        # Blender's int properties are 32-bit.
        if lo is not None:
            kw["min"] = max(int(lo) + (1 if "exclusiveMinimum" in prop else 0), -2**31)
        if hi is not None:
            kw["max"] = min(int(hi) - (1 if "exclusiveMaximum" in prop else 0), 2**31 - 1)
        kw["soft_min"] = prop.get("x-soft-minimum", kw.get("min", -2**31))
        kw["soft_max"] = prop.get("x-soft-maximum", min(kw.get("max", 2**31 - 1), 100000))
        return bpy.props.IntProperty(name=name, description=description, default=int(default or 0), **kw)
    if kind == "number":
        kw = {}
        lo = prop.get("minimum", prop.get("exclusiveMinimum"))
        hi = prop.get("maximum", prop.get("exclusiveMaximum"))
        if lo is not None:
            kw["min"] = float(lo)
        if hi is not None:
            kw["max"] = float(hi)
        if "x-soft-minimum" in prop:
            kw["soft_min"] = float(prop["x-soft-minimum"])
        if "x-soft-maximum" in prop:
            kw["soft_max"] = float(prop["x-soft-maximum"])
        return bpy.props.FloatProperty(name=name, description=description, default=float(default or 0.0),
                                       precision=4, **kw)
    if kind == "boolean":
        return bpy.props.BoolProperty(name=name, description=description, default=bool(default))
    if kind == "array":
        default = default or []
        # A vector only for arrays of one fixed length (a point); any other array is JSON text,
        # so an empty default stays empty instead of becoming zeros.
        size = prop.get("maxItems", 0)
        fixed = prop.get("minItems") == size
        if prop.get("items", {}).get("type") in ("number", "integer") and fixed and 1 <= size <= 32:
            values = (list(default) + [0.0] * size)[:size]
            return bpy.props.FloatVectorProperty(name=name, description=description, size=size,
                                                 default=[float(v) for v in values])
        return bpy.props.StringProperty(name=name, description=description + " (JSON array)",
                                        default=__import__("json").dumps(default))
    return bpy.props.StringProperty(name=name, description=description, default=str(default or ""))


def annotations(schema):
    return {key: property_for(key, prop) for key, prop in schema.get("properties", {}).items()}


def cli_value(schema_prop, value):
    """The --set value the CLI expects for a Blender property value."""
    import json

    kind = schema_prop.get("type")
    if kind == "boolean":
        return "true" if value else "false"
    if kind == "array":
        if isinstance(value, str):
            return value
        return json.dumps([float(v) for v in value])
    if kind == "integer":
        return str(int(value))
    if kind == "number":
        return repr(float(value))
    return str(value)
