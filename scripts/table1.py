#!/usr/bin/python3
"""Table 1: high-frequency preservation and PSF invariance, measured from the continuous
finite-exposure OTF (`sweep mtf --table1`: A = 100, w = 1, T = 1, S = 1, |f| = 0.1, sub-ranges
rho = 0.5, 0.75, 1) against the paper's T → ∞ values (57.7 % / 66.7 % disc, 92.5 % / 100 % bowl).
Writes table1.png, table1.csv and table1.json into $OUT.
"""
import csv
import json
import os
import subprocess

from sweep_common import HERE, out_dir, sweep_module


def main():
    out = out_dir()
    t = sweep_module().table1()
    text = json.dumps(t, indent=2) + "\n"
    with open(os.path.join(out, "table1.json"), "w") as f:
        f.write(text)
    with open(os.path.join(out, "table1.csv"), "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["bokeh", "M", "rho", "hf_measured_percent", "hf_theory_percent", "hf_theory_on_subrange_percent",
                    "invariance_measured_percent", "invariance_theory_percent", "invariance_theory_on_subrange_percent"])
        for name, v in t.items():
            for m in v["measured"]:
                w.writerow([name, v["M"], m["rho"], m["hf_preservation_percent"], v["theory"]["hf_preservation_percent"],
                            m["theory_on_subrange"]["hf_preservation_percent"], m["invariance_percent"],
                            v["theory"]["invariance_percent"], m["theory_on_subrange"]["invariance_percent"]])
    subprocess.run(["/usr/bin/python3", os.path.join(HERE, "plot_mtf.py"), "--table1", os.path.join(out, "table1.json"),
                    os.path.join(out, "table1.png")], check=True)
    for name, v in t.items():
        print("%-5s theory HF %.1f %%, invariance %.1f %%" % (name, v["theory"]["hf_preservation_percent"],
                                                            v["theory"]["invariance_percent"]))
        for m in v["measured"]:
            print("      rho %.2f: HF %.1f %%, invariance %.1f %%" % (m["rho"], m["hf_preservation_percent"],
                                                                    m["invariance_percent"]))


if __name__ == "__main__":
    main()
