"""The golden nets: plan, rules and sensing of every golden PNML/DOT file in this folder."""

from __future__ import annotations

from planner.pnp import PetriNetPlan, compile_plan, default_rules

FETCH = ["goto(platform_a)", "search(sd1,platform_a)", "pick(sd1,platform_a)",
         "goto(platform_b)", "place(sd1,platform_b)"]

PRINTER_RULES = (
    "*if* (and personhere closetotarget) *during* goto *do* skip_action\n"
    "*if* (and personhere (not closetotarget)) *during* goto *do* say_MoveAway; "
    "waitfor_freespace; restart_action\n"
)

# Thesis Fig. 6.5: visit every platform while, in parallel, sensing whether the
# screwdriver can be picked up; then pick it.
FIG_6_5 = (
    "{ goto(platform_a); goto(platform_b); goto(platform_c) } || "
    "{ observe(sd1); < graspable(sd1) ? confirm(sd1) : (not graspable(sd1)) ? ask_help(sd1) > }; "
    "pick(sd1,platform_c)"
)


def cases() -> dict[str, tuple[PetriNetPlan, str]]:
    """File stem -> (net, PNML flavour)."""
    return {
        "fetch_default_rules": (
            compile_plan(FETCH, default_rules(FETCH), sensing={FETCH[1]: "on(sd1,platform_a)"},
                         name="fetch"),
            "pnpgen",
        ),
        "printer_jarp": (
            compile_plan("goto_printer|30; say_hello; goto_home|15", PRINTER_RULES,
                         name="DIAG_printer"),
            "jarp",
        ),
        "inline_operators": (
            compile_plan("LABEL_start; a; < c ? p : (not c) ? q >; {x; y} || {z}; "
                         "!*if* obstacle *do* wait; restart_action!; w",
                         "*if* action_failed *during* w *do* GOTO_start", name="operators"),
            "pnpgen",
        ),
        "fig_6_5": (compile_plan(FIG_6_5, name="fig_6_5"), "pnpgen"),
    }
