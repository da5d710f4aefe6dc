"""The paper's published figures, to print beside ours (never read at run time
from anywhere else). Source: Section 4.4, Tables 7 and 8 of "Cooperative
control for a ROV-based deep-sea mining vehicle with learned uncertain
nonlinear dynamics". Metric keys as in metrics.METRICS, metres.

"< 0.01" in Table 8 (LMPC average synchronization deviation) is stored as
0.01 with the qualifier "<" in QUALIFIERS.
"""

#: Table 7 (MRT path tracking) and Table 8 (sinkage, HROV synchronization):
#: LMPC with the Table 4 weights, MPC with the Table 6 weights.
TABLES_7_8 = {
    "lmpc": {"path_avg": 0.01, "path_max": 0.02,        # Table 7
             "sinkage_avg": 0.01, "sinkage_max": 0.02,  # Table 8
             "sync_avg": 0.01, "sync_max": 0.01},       # Table 8 ("< 0.01", 0.01)
    "mpc": {"path_avg": 0.09, "path_max": 0.26,         # Table 7
            "sinkage_avg": 0.02, "sinkage_max": 0.04,   # Table 8
            "sync_avg": 0.08, "sync_max": 0.24},        # Table 8
}
QUALIFIERS = {("lmpc", "sync_avg"): "<"}

#: Section 4.4 text: the MPC with the LMPC's (Table 4) weights; no max sync given.
MPC_TABLE4_WEIGHTS = {"path_avg": 0.32, "path_max": 0.81, "sinkage_avg": 0.03,
                      "sinkage_max": 0.08, "sync_avg": 0.32, "sync_max": None}

#: Fig. 7 / Section 4.4: the four disturbance cases, as the paper describes them.
FIG7_TEXT = {
    "NoOcdRan": "path and synchronization deviation essentially zero",
    "Ocd": "relatively small",
    "OcdRan": "only a little larger than Ocd; almost the same as OcdRanGs",
    "OcdRanGs": "only a little larger than Ocd; almost the same as OcdRan",
}

SOURCE = {"path_avg": "Table 7", "path_max": "Table 7", "sinkage_avg": "Table 8",
          "sinkage_max": "Table 8", "sync_avg": "Table 8", "sync_max": "Table 8"}


def paper_text(controller: str, key: str) -> str:
    """The paper's figure as printed, e.g. '< 0.01'."""
    v = TABLES_7_8[controller][key]
    q = QUALIFIERS.get((controller, key), "")
    return f"{q} {v:.2f}".strip()
