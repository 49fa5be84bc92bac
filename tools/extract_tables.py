#!/usr/bin/env python3
"""Transcribe Tables 1 and 2 of Poll & Schumann (2025) from the extracted paper text
into data/aircraft.csv. Run once; the CSV is the committed source of truth and the
design-optimum tests check it against the model. Usage:
    python3 tools/extract_tables.py ../shared/paper/poll-schumann-2025-part3.txt > data/aircraft.csv
"""
import re, sys

text = open(sys.argv[1], encoding="utf-8").read().splitlines()
code_re = re.compile(r"^[A-Z0-9]{4}$")
num = lambda s: s.replace(" ", "")

def rows_after(start, ncols, need_code=True):
    out = []
    for line in text[start:]:
        parts = [p.strip() for p in line.split("\t") if p.strip() != ""]
        if need_code and parts and code_re.match(parts[0]) and len(parts) == ncols:
            out.append(parts)
        elif not need_code and len(parts) == ncols and re.match(r"^\d{4}$", parts[0]):
            out.append(parts)
    return out

# Table 1: second, complete copy begins at the line 'ICAO\tFlight\tOPR...' (line ~382).
t1 = []
for i, line in enumerate(text):
    if line.startswith("ICAO\tFlight\tOPR") or line.startswith("ICAO\tFirst Flight\tNominal OPR\tNominal BPR\t$(F_{00})_{ISA}$"):
        for l in text[i + 1:]:
            parts = [p.strip() for p in l.split("\t") if p.strip()]
            if len(parts) == 13 and code_re.match(parts[0]):
                t1.append(parts)
            elif parts and not code_re.match(parts[0]):
                break
last_codes = ["E190", "E195", "E290", "E295", "MD82", "MD83", "GLF5", "CRJ9", "DC93", "RJ1H"]
for i, line in enumerate(text):
    if line.startswith("Flight\tOPR\tBPR\t(kN)"):
        block = []
        for l in text[i + 1:]:
            parts = [p.strip() for p in l.split("\t") if p.strip()]
            if len(parts) == 12 and re.match(r"^\d{4}$", parts[0]):
                block.append(parts)
            else:
                break
        assert len(block) == 10, block
        t1 += [[c] + p for c, p in zip(last_codes, block)]
t2 = []
for i, line in enumerate(text):
    if line.startswith("ICAO\t(m"):
        for l in text[i + 1:]:
            parts = [num(p.strip()) for p in l.split("\t") if p.strip()]
            if len(parts) == 15 and code_re.match(parts[0]):
                t2.append(parts)
            elif parts and not code_re.match(parts[0]):
                break
assert len(t1) == 67, len(t1)
assert len(t2) == 67, len(t2)
c1 = [r[0] for r in t1]
c2 = [r[0] for r in t2]
assert c1 == c2, list(zip(c1, c2))
assert len(set(c1)) == 67
header = ("icao,first_flight_year,nominal_opr,nominal_bpr,max_takeoff_thrust_kn,"
          "max_takeoff_fuel_flow_kg_s,flight_idle_fuel_flow_kg_s,m_ec,tr_ec,eta_o_do,eta_1,"
          "c_t_do,tet_mcc_k,wing_area_m2,wing_span_m,fuselage_width_m,sweep_deg,psi_0,psi_6,"
          "m_do,reynolds_do,c_l_do,m_tf,j_1,j_2,fl_mo,m_mo")
print(header)
for a, b in zip(t1, t2):
    vals = a + b[1:]
    for v in vals[1:]:
        float(v)
    print(",".join(vals))
