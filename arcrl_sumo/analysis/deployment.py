"""The deployment studies' report (rows of :mod:`arcrl_sumo.experiment.deployment`)."""

from __future__ import annotations

from collections.abc import Mapping, Sequence


def report(rows: Sequence[Mapping]) -> dict:
    """Per variant: memory, completion, collisions, gates, shield and adaptation figures."""
    out = {}
    for variant in dict.fromkeys(r["variant"] for r in rows):  # in their order
        chosen = [r for r in rows if r["variant"] == variant]
        policies = [r["policy"] for r in chosen if r["policy"]]
        steps = sum(r["steps"] for r in chosen)
        interventions = sum(r["shield"].get("projected", 0) + r["shield"].get("replaced", 0)
                            for r in chosen)  # fmt: skip
        candidates = sum(p.get("adapt_candidates", 0) for p in policies)
        discarded = sum(p.get("adapt_overrun", 0) + p.get("adapt_late", 0) for p in policies)
        km = sum(r["distance_km"] for r in chosen)
        out[variant] = {
            "episodes": len(chosen),
            "completed": sum(r["completed"] for r in chosen),
            "collisions": sum(r["collisions"] for r in chosen),
            "collisions_per_1000_km": 1000.0 * sum(r["collisions"] for r in chosen) / km
            if km > 0
            else None,
            "memory_bytes": chosen[0]["memory_bytes"],
            "gate_max_mean": _mean(p.get("gate_max_mean") for p in policies),
            "gate_entropy_mean": _mean(p.get("gate_entropy_mean") for p in policies),
            "shield_intervention_rate": interventions / steps
            if chosen[0]["shielded"] and steps
            else None,
            "late_policy": sum(p.get("late_policy", 0) for p in policies),
            "inference_overruns": sum(p.get("inference_overruns", 0) for p in policies),
            "adaptation_candidates": candidates,
            "adaptation_kept": (candidates - discarded) / candidates if candidates else None,
        }
    return out


def _mean(values) -> float | None:
    present = [float(v) for v in values if v is not None]
    return sum(present) / len(present) if present else None


def format_report(result: Mapping) -> str:
    """The report as text (one line per variant)."""
    lines = [f"deployment studies on {result['episodes_from']} (held-out episodes)"]
    for variant, r in result["variants"].items():
        before, after = r["memory_bytes"]
        parts = [
            f"{variant}: completed {r['completed']}/{r['episodes']}",
            f"collisions {r['collisions']}",
            f"weights {after / 1024:.0f} KiB ({1 - after / before:.0%} less than fp32)",
            f"gate max {r['gate_max_mean']:.3f}, gate entropy {r['gate_entropy_mean']:.3f}",
        ]
        if r["shield_intervention_rate"] is not None:
            parts.append(f"shield interventions {r['shield_intervention_rate']:.2%}")
        if r["adaptation_candidates"]:
            parts.append(f"adaptation kept {r['adaptation_kept']:.1%} of "
                         f"{r['adaptation_candidates']} candidates")  # fmt: skip
        parts.append(f"late policy outputs replaced {r['late_policy']}")
        lines.append("; ".join(parts))
    return "\n".join(lines)
