#!/usr/bin/env python3
"""Builds assets/catalogue.ron from ALFRED's facts (shared/reference/alfred-catalog.json).

ALFRED's data gives the type list, the receptacle relations, the heat/cool/clean/slice
affordances and how often each type appears in each room type's floor plans. What ALFRED does not list (pickupable, toggleable, dirtyable, default sizes,
shapes, colours, where a type is placed) comes from AI2-THOR's object documentation and is
written in the table below. Run from the repository root:

    python3 tools/build_catalogue.py ../shared/reference/alfred-catalog.json > assets/catalogue.ron
"""
import json
import sys

# type: (size x, y, z in metres, shape, colour hex, placement)
# placement: Floor (stands on the floor), Surface (rests on a receptacle), Wall (mounted on a wall),
# Fixture (a part fixed on or in furniture: basins, burners, knobs, faucets).
TABLE = {
    "AlarmClock": ((0.15, 0.10, 0.07), "Box", "#3a3f4a", "Surface"),
    "Apple": ((0.08, 0.09, 0.08), "Sphere", "#c0262d", "Surface"),
    "AppleSliced": ((0.08, 0.09, 0.012), "Box", "#f3e3a8", "Surface"),
    "ArmChair": ((0.85, 0.90, 0.85), "Sofa", "#6b4f3a", "Floor"),
    "BaseballBat": ((0.07, 0.07, 0.85), "Cylinder", "#b58a55", "Surface"),
    "BasketBall": ((0.24, 0.24, 0.24), "Sphere", "#d9641e", "Surface"),
    "Bathtub": ((1.60, 0.55, 0.75), "Basin", "#f2f2f0", "Floor"),
    "BathtubBasin": ((1.40, 0.04, 0.60), "Box", "#e6eef2", "Fixture"),
    "Bed": ((1.60, 0.55, 2.05), "Bed", "#8fa6c7", "Floor"),
    "Blinds": ((1.00, 1.00, 0.04), "Box", "#e8e2d0", "Wall"),
    "Book": ((0.16, 0.04, 0.23), "Box", "#2b5d8c", "Surface"),
    "Boots": ((0.12, 0.30, 0.28), "Box", "#4a3524", "Surface"),
    "Bowl": ((0.16, 0.07, 0.16), "Bowl", "#e8d9b5", "Surface"),
    "Box": ((0.35, 0.25, 0.30), "Box", "#b48a58", "Surface"),
    "Bread": ((0.12, 0.11, 0.26), "Box", "#c58b43", "Surface"),
    "BreadSliced": ((0.11, 0.10, 0.015), "Box", "#e7c98f", "Surface"),
    "ButterKnife": ((0.02, 0.015, 0.20), "Utensil", "#c9ccd1", "Surface"),
    "Cabinet": ((0.60, 0.80, 0.55), "Cabinet", "#9c7a55", "Floor"),
    "Candle": ((0.06, 0.12, 0.06), "Cylinder", "#f4efe1", "Surface"),
    "Cart": ((0.70, 0.90, 0.45), "Shelf", "#7f8790", "Floor"),
    "CD": ((0.12, 0.005, 0.12), "Plate", "#d5d8de", "Surface"),
    "CellPhone": ((0.07, 0.01, 0.14), "Box", "#1d1f24", "Surface"),
    "Chair": ((0.45, 0.90, 0.45), "Chair", "#7a5a3c", "Floor"),
    "Cloth": ((0.25, 0.02, 0.25), "Box", "#c44f7a", "Surface"),
    "CoffeeMachine": ((0.25, 0.38, 0.30), "Box", "#2e2e33", "Surface"),
    "CounterTop": ((1.50, 0.05, 0.65), "Box", "#d8d2c4", "Floor"),
    "CreditCard": ((0.085, 0.004, 0.055), "Box", "#3d6fb6", "Surface"),
    "Cup": ((0.08, 0.11, 0.08), "Cylinder", "#9fc5d6", "Surface"),
    "Curtains": ((1.20, 2.00, 0.05), "Box", "#a3413d", "Wall"),
    "Desk": ((1.20, 0.75, 0.60), "Table", "#8b6b4a", "Floor"),
    "DeskLamp": ((0.20, 0.45, 0.20), "Lamp", "#d9c27a", "Surface"),
    "DishSponge": ((0.10, 0.03, 0.07), "Box", "#e6d23c", "Surface"),
    "Drawer": ((0.50, 0.18, 0.50), "Cabinet", "#a5835e", "Floor"),
    "Dresser": ((1.10, 0.85, 0.50), "Cabinet", "#7d5a3f", "Floor"),
    "Egg": ((0.045, 0.06, 0.045), "Sphere", "#f1e7d2", "Surface"),
    "EggCracked": ((0.08, 0.02, 0.08), "Plate", "#f5c542", "Surface"),
    "Faucet": ((0.06, 0.25, 0.20), "Cylinder", "#c0c4c8", "Fixture"),
    "FloorLamp": ((0.35, 1.60, 0.35), "Lamp", "#e0cf9a", "Floor"),
    "Footstool": ((0.40, 0.40, 0.40), "Box", "#6d5846", "Floor"),
    "Fork": ((0.025, 0.015, 0.19), "Utensil", "#c9ccd1", "Surface"),
    "Fridge": ((0.75, 1.80, 0.70), "Cabinet", "#dfe3e6", "Floor"),
    "GarbageCan": ((0.30, 0.40, 0.30), "Basin", "#5a6068", "Floor"),
    "Glassbottle": ((0.07, 0.26, 0.07), "Bottle", "#5f9e76", "Surface"),
    "HandTowel": ((0.25, 0.35, 0.03), "Box", "#8fc1d4", "Surface"),
    "HandTowelHolder": ((0.30, 0.05, 0.08), "Box", "#b7bbc0", "Wall"),
    "HousePlant": ((0.35, 0.60, 0.35), "Plant", "#3f8a3a", "Floor"),
    "Kettle": ((0.20, 0.22, 0.16), "Mug", "#b9bec4", "Surface"),
    "KeyChain": ((0.05, 0.01, 0.07), "Box", "#d4b23a", "Surface"),
    "Knife": ((0.03, 0.02, 0.30), "Utensil", "#b0b4ba", "Surface"),
    "Ladle": ((0.08, 0.06, 0.32), "Utensil", "#a9adb3", "Surface"),
    "Lamp": ((0.30, 0.60, 0.30), "Lamp", "#d8c48a", "Surface"),
    "Laptop": ((0.34, 0.02, 0.24), "Laptop", "#4b4f57", "Surface"),
    "LaundryHamper": ((0.45, 0.60, 0.45), "Basin", "#c7b28a", "Floor"),
    "LaundryHamperLid": ((0.45, 0.03, 0.45), "Box", "#b9a47d", "Surface"),
    "Lettuce": ((0.16, 0.15, 0.16), "Sphere", "#6fb843", "Surface"),
    "LettuceSliced": ((0.15, 0.14, 0.02), "Box", "#9fd46a", "Surface"),
    "LightSwitch": ((0.08, 0.12, 0.02), "Box", "#efefea", "Wall"),
    "Microwave": ((0.50, 0.30, 0.38), "Cabinet", "#3b3f45", "Surface"),
    "Mirror": ((0.60, 0.80, 0.03), "Box", "#cfe3ea", "Wall"),
    "Mug": ((0.09, 0.10, 0.09), "Mug", "#e4e0d6", "Surface"),
    "Newspaper": ((0.30, 0.015, 0.40), "Box", "#d9d6cc", "Surface"),
    "Ottoman": ((0.60, 0.42, 0.60), "Box", "#6a5a8a", "Floor"),
    "Painting": ((0.80, 0.60, 0.04), "Box", "#b07d3a", "Wall"),
    "Pan": ((0.28, 0.06, 0.45), "Bowl", "#3a3a3e", "Surface"),
    "PaperTowel": ((0.20, 0.01, 0.20), "Box", "#f3f3ef", "Surface"),
    "PaperTowelRoll": ((0.11, 0.26, 0.11), "Cylinder", "#f3f3ef", "Surface"),
    "Pen": ((0.012, 0.012, 0.14), "Cylinder", "#1f3c88", "Surface"),
    "Pencil": ((0.01, 0.01, 0.18), "Cylinder", "#e6b422", "Surface"),
    "PepperShaker": ((0.045, 0.10, 0.045), "Bottle", "#2d2d2d", "Surface"),
    "Pillow": ((0.50, 0.15, 0.35), "Box", "#e9e4f2", "Surface"),
    "Plate": ((0.24, 0.02, 0.24), "Plate", "#f2f0ea", "Surface"),
    "Plunger": ((0.13, 0.45, 0.13), "Cylinder", "#8a2e2a", "Floor"),
    "Poster": ((0.50, 0.70, 0.02), "Box", "#5b7fa8", "Wall"),
    "Pot": ((0.26, 0.15, 0.26), "Bowl", "#6f747b", "Surface"),
    "Potato": ((0.08, 0.07, 0.11), "Sphere", "#a8824f", "Surface"),
    "PotatoSliced": ((0.07, 0.06, 0.012), "Box", "#e8d6a0", "Surface"),
    "RemoteControl": ((0.05, 0.02, 0.17), "Box", "#26282c", "Surface"),
    "Safe": ((0.45, 0.45, 0.45), "Cabinet", "#55595f", "Floor"),
    "SaltShaker": ((0.045, 0.10, 0.045), "Bottle", "#f0f0f0", "Surface"),
    "ScrubBrush": ((0.08, 0.35, 0.08), "Cylinder", "#3c79c9", "Floor"),
    "Shelf": ((0.80, 0.04, 0.30), "Box", "#a0825f", "Wall"),
    "ShowerCurtain": ((1.40, 1.80, 0.03), "Box", "#9fc9c2", "Fixture"),
    "ShowerDoor": ((0.90, 1.90, 0.03), "Box", "#d7edf2", "Floor"),
    "ShowerGlass": ((0.90, 1.90, 0.02), "Box", "#d7edf2", "Floor"),
    "ShowerHead": ((0.12, 0.10, 0.20), "Cylinder", "#c0c4c8", "Wall"),
    "Sink": ((0.60, 0.85, 0.55), "Cabinet", "#e6e8ea", "Floor"),
    "SinkBasin": ((0.45, 0.05, 0.38), "Basin", "#cfd6db", "Fixture"),
    "SoapBar": ((0.08, 0.03, 0.05), "Box", "#f0c6d6", "Surface"),
    "SoapBottle": ((0.07, 0.19, 0.07), "Bottle", "#56a3c9", "Surface"),
    "Sofa": ((2.00, 0.85, 0.90), "Sofa", "#5b6e8a", "Floor"),
    "Spatula": ((0.07, 0.02, 0.30), "Utensil", "#2a2a2a", "Surface"),
    "Spoon": ((0.04, 0.015, 0.17), "Utensil", "#c9ccd1", "Surface"),
    "SprayBottle": ((0.09, 0.25, 0.07), "Bottle", "#3ba7a0", "Surface"),
    "Statue": ((0.12, 0.28, 0.12), "Cylinder", "#8c8a84", "Surface"),
    "StoveBurner": ((0.24, 0.02, 0.24), "Plate", "#202022", "Fixture"),
    "StoveKnob": ((0.05, 0.05, 0.03), "Cylinder", "#d0d0d0", "Fixture"),
    "DiningTable": ((1.40, 0.76, 0.90), "Table", "#8a6240", "Floor"),
    "CoffeeTable": ((1.00, 0.45, 0.60), "Table", "#6d4c33", "Floor"),
    "SideTable": ((0.50, 0.60, 0.50), "Table", "#7a5638", "Floor"),
    "TeddyBear": ((0.25, 0.35, 0.20), "Sphere", "#9a6a3e", "Surface"),
    "Television": ((1.10, 0.65, 0.08), "Laptop", "#151618", "Surface"),
    "TennisRacket": ((0.28, 0.03, 0.68), "Box", "#3e8f4a", "Surface"),
    "TissueBox": ((0.24, 0.10, 0.12), "Box", "#a8d5e2", "Surface"),
    "Toaster": ((0.28, 0.20, 0.18), "Box", "#b8bcc2", "Surface"),
    "Toilet": ((0.40, 0.75, 0.65), "Chair", "#f4f4f2", "Floor"),
    "ToiletPaper": ((0.11, 0.11, 0.11), "Cylinder", "#fbfbf8", "Surface"),
    "ToiletPaperHanger": ((0.15, 0.05, 0.10), "Box", "#b7bbc0", "Wall"),
    "ToiletPaperRoll": ((0.11, 0.11, 0.11), "Cylinder", "#e9e2d0", "Surface"),
    "Tomato": ((0.08, 0.07, 0.08), "Sphere", "#d9372b", "Surface"),
    "TomatoSliced": ((0.075, 0.07, 0.012), "Box", "#ea6a55", "Surface"),
    "Towel": ((0.45, 0.60, 0.04), "Box", "#d9c3a5", "Surface"),
    "TowelHolder": ((0.55, 0.06, 0.08), "Box", "#b7bbc0", "Wall"),
    "TVStand": ((1.40, 0.50, 0.45), "Cabinet", "#4f3f33", "Floor"),
    "Vase": ((0.14, 0.28, 0.14), "Bottle", "#4a6fa5", "Surface"),
    "Watch": ((0.045, 0.015, 0.05), "Box", "#c2a14a", "Surface"),
    "WateringCan": ((0.32, 0.25, 0.14), "Mug", "#3f8f5f", "Surface"),
    "Window": ((1.00, 1.00, 0.05), "Box", "#b9dcef", "Wall"),
    "WineBottle": ((0.08, 0.32, 0.08), "Bottle", "#4b1f2b", "Surface"),
}

# Types ALFRED refers to (frequencies, state rules) that its 108-type list leaves out.
EXTRA_TYPES = ["Faucet", "Lamp", "ShowerCurtain", "ShowerHead"]
# AI2-THOR's affordances that ALFRED's data does not carry.
PICKUPABLE = set(
    "AlarmClock Apple AppleSliced BaseballBat BasketBall Book Boots Bowl Box Bread BreadSliced ButterKnife "
    "Candle CD CellPhone Cloth CreditCard Cup DishSponge Egg EggCracked Fork Glassbottle HandTowel Kettle "
    "KeyChain Knife Ladle Laptop Lettuce LettuceSliced Mug Newspaper Pan PaperTowel PaperTowelRoll Pen Pencil "
    "PepperShaker Pillow Plate Plunger Pot Potato PotatoSliced RemoteControl SaltShaker ScrubBrush SoapBar "
    "SoapBottle Spatula Spoon SprayBottle Statue TeddyBear TennisRacket TissueBox ToiletPaper ToiletPaperRoll "
    "Tomato TomatoSliced Towel Vase Watch WateringCan WineBottle".split()
)
TOGGLEABLE = set(
    "CoffeeMachine DeskLamp Faucet FloorLamp Lamp Laptop LightSwitch Microwave ShowerHead StoveKnob "
    "Television Toaster Candle".split()
)
DIRTYABLE = set("Bed Bowl Cloth Cup Mirror Mug Pan Plate Pot".split())
EXTRA_OPENABLE = set("Laptop".split())
EXTRA_SLICED = {"EggCracked": "Egg"}
# Articulated furniture: the URDF model under assets/ each type uses unless a scene names another.
ASSETS = {"Fridge": "urdf/fridge.urdf", "Cabinet": "urdf/cabinet.urdf", "Microwave": "urdf/microwave.urdf", "Safe": "urdf/safe.urdf", "Drawer": "urdf/drawer.urdf", "Box": "urdf/box.urdf", "Laptop": "urdf/laptop.urdf"}
# Receptacles whose contents are carried with them when picked up come from ALFRED's list.
# ALFRED's state rules (../shared/reference/alfred-rules.md) as facts of the types that apply them.
CONTENTS_RULES = {
    "Microwave": "HeatWhenOnAndClosed",
    "StoveBurner": "HeatWhenOn",
    "Toaster": "HeatWhenOn",
    "Fridge": "CoolWhenClosed",
    "Faucet": 'WashWhenOn(basin: "SinkBasin")',
}
CUTS = set("Knife ButterKnife".split())
SLICE_PIECES = {"Egg": 1, "Bread": 5}
DRIVES = {"StoveKnob": "StoveBurner"}


def ron_str_list(xs):
    return "[" + ", ".join('"%s"' % x for x in xs) + "]"


def colour(h):
    return "(%d, %d, %d)" % (int(h[1:3], 16), int(h[3:5], 16), int(h[5:7], 16))


def main():
    d = json.load(open(sys.argv[1]))
    sliced = dict(d["sliced_types"])
    sliced.update(EXTRA_SLICED)
    types = list(d["object_types"]) + EXTRA_TYPES + list(sliced)
    missing = [t for t in types if t not in TABLE]
    if missing:
        sys.exit("no size/shape/colour for: %s" % missing)
    heatable, coolable, cleanable = set(d["heatable"]), set(d["coolable"]), set(d["cleanable"])
    sliceable = set(d["sliceable"])
    openable = set(d["openable_types"]) | EXTRA_OPENABLE
    movable = set(d["movable_receptacles"])
    accepts = d["receptacle_accepts"]
    out = []
    out.append("// Hearth's object catalogue: one entry per AI2-THOR object type.")
    out.append("// Generated by tools/build_catalogue.py from ALFRED's alfred-catalog.json; edit the script, not this file.")
    out.append("// size_m is the default bounding box (x, y, z) in metres; colour is sRGB.")
    out.append("Catalogue(")
    out.append("    version: 1,")
    out.append("    types: [")
    for t in types:
        size, shape, col, placement = TABLE[t]
        source = "Alfred" if t in d["object_types"] else ("Sliced" if t in sliced else "Extra")
        out.append("        ObjectType(")
        out.append('            name: "%s",' % t)
        out.append("            source: %s," % source)
        out.append("            size_m: (%g, %g, %g)," % size)
        out.append("            shape: %s," % shape)
        out.append("            colour: %s," % colour(col))
        out.append("            placement: %s," % placement)
        flags = []
        for name, cond in [
            ("pickupable", t in PICKUPABLE),
            ("openable", t in openable),
            ("toggleable", t in TOGGLEABLE),
            ("sliceable", t in sliceable),
            ("dirtyable", t in DIRTYABLE),
            ("cleanable", t in cleanable),
            ("heatable", t in heatable),
            ("coolable", t in coolable),
            ("movable_receptacle", t in movable),
            ("cuts", t in CUTS),
        ]:
            if cond:
                flags.append("%s: true" % name)
        if flags:
            out.append("            " + ", ".join(flags) + ",")
        if t in accepts:
            out.append("            accepts: Some(%s)," % ron_str_list(accepts[t]))
        if t in sliced:
            out.append('            sliced_from: Some("%s"),' % sliced[t])
        if t in ASSETS:
            out.append('            asset: Some("%s"),' % ASSETS[t])
        freq = {room: f[t] for room, f in sorted(d["object_type_frequency_by_room"].items()) if t in f}
        if freq:
            out.append("            room_frequency: {%s}," % ", ".join('"%s": %g' % kv for kv in freq.items()))
        if t in CONTENTS_RULES:
            out.append("            contents_rule: Some(%s)," % CONTENTS_RULES[t])
        if t in SLICE_PIECES:
            out.append("            slice_pieces: %d," % SLICE_PIECES[t])
        if t in DRIVES:
            out.append('            drives: Some("%s"),' % DRIVES[t])
        out.append("        ),")
    out.append("    ],")
    out.append(")")
    print("\n".join(out))


main()
