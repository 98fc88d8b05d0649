"""Writes the hostile seed inputs of tests/fuzz_loaders.rs (run from the repository root).

Each file is a case a loader must refuse with an error naming the file (or accept),
never with a panic, a hang or unbounded memory. Valid seeds are the files in data/.
"""
import pathlib

root = pathlib.Path(__file__).resolve().parent
ref = (root.parents[1] / "data/vehicles/reference.toml").read_text()
foil = (root.parents[1] / "data/airfoils/naca0012_re150k.csv").read_text()


def put(kind, name, text, mode="w"):
    d = root / kind
    d.mkdir(parents=True, exist_ok=True)
    p = d / name
    if isinstance(text, bytes):
        p.write_bytes(text)
    else:
        p.write_text(text)


def props(n):
    """The reference vehicle with n propellers spread over the span."""
    a = ref.index("mounts = [")
    b = ref.index("]", a) + 1
    rows = "".join(
        "  {{ x_m = 0.30, y_m = {:.4f}, z_m = 0.0, spin = {} }},\n".format(
            -0.45 + 0.9 * i / (n - 1), "1.0" if i % 2 == 0 else "-1.0"
        )
        for i in range(n)
    )
    return ref[:a] + "mounts = [\n" + rows + "]" + ref[b:]


vehicle = {
    "empty.toml": "",
    "binary.toml": bytes(range(256)) * 4,
    "bom_crlf.toml": "\ufeff" + ref.replace("\n", "\r\n"),
    "deep_arrays.toml": "x = " + "[" * 3000 + "]" * 3000 + "\n",
    "deep_tables.toml": "x = " + "{a=" * 2000 + "1" + "}" * 2000 + "\n",
    "long_line.toml": "name = \"" + "a" * 20_000 + "\n",
    "huge_number.toml": ref.replace("mass_kg = 2.0", "mass_kg = 1e309"),
    "nan_mass.toml": ref.replace("mass_kg = 2.0", "mass_kg = nan"),
    "inf_span.toml": ref.replace("span_m = ", "span_m = inf # was ", 1),
    "many_samples.toml": ref + "\n[propulsion.metamodel]\nsamples = 100000000\n",
    "many_centres.toml": ref + "\n[propulsion.metamodel]\nmax_centres = 1000000\n",
    "many_fins.toml": ref.replace("count = 2 ", "count = 1000000000000 ", 1),
    "negative_count.toml": ref.replace("count = 2 ", "count = -1 ", 1),
    "duplicate_key.toml": ref.replace("mass_kg = 2.0", "mass_kg = 2.0\nmass_kg = 3.0"),
    "string_for_number.toml": ref.replace("mass_kg = 2.0", 'mass_kg = "2.0"'),
    "missing_blade.toml": ref.replace("../propellers/apcsf_11x4.7.csv", "../propellers/none.csv"),
    "blade_is_dir.toml": ref.replace("../propellers/apcsf_11x4.7.csv", "../propellers"),
    "unicode_keys.toml": "[mäss]\nmass_kg = 2\n\"\u202e\" = 1\n",
    # 12 propellers with a fin behind each: valid (the force build-up once held 8)
    "props_12.toml": props(12).replace("count = 2 ", "count = 12 ", 1),
    # 17 propellers: beyond the loader's limit of 16
    "many_props.toml": props(17),
}
for k, v in vehicle.items():
    put("vehicle", k, v)

header = "alpha_deg,cl,cd,cm\n"
airfoil = {
    "empty.csv": "",
    "header_only.csv": header,
    "binary.csv": bytes(range(256)) * 4,
    "nan.csv": header + "-180,0,0.1,0\n0,nan,0.01,0\n180,0,0.1,0\n",
    "inf.csv": header + "-180,0,0.1,0\n0,inf,0.01,0\n180,0,0.1,0\n",
    "huge.csv": header + "-180,0,0.1,0\n0,1e308,1e308,0\n180,0,0.1,0\n",
    "duplicate_alpha.csv": header + "-180,0,0.1,0\n0,0,0.01,0\n0,0.1,0.01,0\n180,0,0.1,0\n",
    "decreasing.csv": header + "180,0,0.1,0\n0,0,0.01,0\n-180,0,0.1,0\n",
    "one_row.csv": header + "0,0,0.01,0\n",
    "narrow_range.csv": header + "-5,-0.5,0.01,0\n5,0.5,0.01,0\n",
    "three_columns.csv": "alpha_deg,cl,cd\n0,0,0.01\n",
    "ragged.csv": header + "0,0,0.01\n",
    "long_token.csv": header + "0," + "9" * 20_000 + ",0.01,0\n",
    "bom_crlf.csv": "\ufeff" + foil.replace("\n", "\r\n"),
    "semicolons.csv": foil.replace(",", ";"),
    "comma_decimal.csv": header + "0,\"0,5\",0.01,0\n",
}
for k, v in airfoil.items():
    put("airfoil", k, v)

sched_h = "time_s,elevator_deg,throttle_v\n"
schedule = {
    "empty.csv": "",
    "header_only.csv": sched_h,
    "backwards.csv": sched_h + "1,0,6\n0,0,6\n",
    "repeated_time.csv": sched_h + "0,0,6\n0,0,7\n",
    "nan_throttle.csv": sched_h + "0,0,nan\n",
    "huge_time.csv": sched_h + "0,0,6\n1e300,0,6\n",
    "binary.csv": bytes(range(256)) * 4,
}
for k, v in schedule.items():
    put("schedule", k, v)
print("wrote", sum(len(x) for x in (vehicle, airfoil, schedule)), "seeds under", root)
