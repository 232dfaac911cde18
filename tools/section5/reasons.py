"""Which diagnostics explain a claim that does not hold, in full and in a line."""
from .paired import DECIDES
from .words import EQUAL

# Claim id -> the diagnostics that may explain it when it does not hold, each with the
# words its evidence must contain for it to apply (None: always). Any claim whose evidence
# says the lost-synchronism counts decided also consults diagnostic 6.
CITES = {
    "1": [("4", None), ("5a", None), ("3", None)],
    "2": [("4", None), ("3", None)],
    "3": [("1a", EQUAL), ("2a", None)],
    "4": [("1a", EQUAL), ("2a", None)],
    "5": [("3", None)],
    "6": [("1a", EQUAL)],
    "8": [("1a", EQUAL), ("2b", None), ("5a", None)],
    "9a": [("1b", EQUAL), ("2d", None)],
    "9b": [("1b", EQUAL), ("2c", None)],
    "10": [("5b", None)],
    "10s": [("6", None)],
    "11": [("5c", None)],
    "11b": [("7", None)],
    "12": [("6", None)],
}


def cites(cid, evidence):
    listed = list(CITES.get(cid, []))
    if DECIDES in evidence and all(key != "6" for key, _ in listed):
        listed.append(("6", None))
    return listed


def consulted(cid, evidence, diagnostics):
    """(the diagnostics a claim consults, the keys it skips: their words not in evidence)."""
    listed = cites(cid, evidence)
    used = [diagnostics[key] for key, words in listed if words is None or words in evidence]
    skipped = [key for key, words in listed if not (words is None or words in evidence)]
    return used, skipped


def reason_line(cid, evidence, diagnostics):
    """The reason in a line: the first diagnostic met, with how many more."""
    met = [d for d in consulted(cid, evidence, diagnostics)[0] if d.met]
    if not met:
        return "no diagnostic of this tool explains it"
    more = f" (+{len(met) - 1} more)" if len(met) > 1 else ""
    return f"({met[0].key}) {met[0].title}{more}"


def reason(cid, evidence, diagnostics):
    """Why a claim that does not hold fails here: the diagnostics whose rule is met (and
    those not computed, naming the file absent), or all consulted when none is met."""
    listed = cites(cid, evidence)
    if not listed:
        return f"no diagnostic of this tool addresses claim {cid}; the evidence gives its numbers"
    used, skipped = consulted(cid, evidence, diagnostics)
    met = [d for d in used if d.met]
    absent = [d for d in used if d.met is None]
    if met:
        return "; ".join(d.sentence() for d in met + absent)
    note = "; ".join(f"({key}) not consulted: the evidence has no '{words}'"
                     for key, words in listed if key in skipped)
    pieces = [d.sentence() for d in used] + ([note] if note else [])
    head = "no diagnostic could be computed: " if len(absent) == len(used) and used else \
        "none of the diagnostics explains it: "
    return head + "; ".join(pieces)
