/** <module> Tests of the query allow-list (relations.pl) and fact reading (sandy.pl)
*/
:- use_module('../sandy').

:- begin_tests(queries).

test(property_goal_reads_prop) :-
    kb_new(M),
    kb_apply(M, [tell(instance_of(pa, object)), tell(color(pa, yellow))], true, committed(_)),
    kb_run_text(M, "color(X, yellow)", ok(['X'], [[pa]])),
    kb_drop(M).

test(conjunction_with_shared_variable) :-
    kb_new(M),
    kb_apply(M, [tell(is_a(box, object)), tell(instance_of(b, box)),
                 tell(instance_of(pa, object)), tell(on(b, pa))], true, committed(_)),
    kb_run_text(M, "instance_of(B, box), on(B, pa)", ok(['B'], [[b]])),
    kb_drop(M).

test(side_effects_are_refused) :-
    kb_new(M),
    forall(member(G, ["halt", "assertz(on(a,b))", "shell(ls)", "call(true)", "X"]),
           kb_run_text(M, G, error(_, _))),
    kb_drop(M).

test(rules_are_not_facts) :-
    kb_new(M),
    kb_parse_fact(M, "on(a, b) :- true", error(value, _)),
    kb_parse_fact(M, "on(X, b)", error(value, _)),
    kb_parse_fact(M, "on(a, b)", ok(on(a, b))),
    kb_drop(M).

test(hostile_atoms_are_data) :-
    kb_new(M),
    Name = '\'), halt, (\'',
    kb_apply(M, [tell(instance_of(Name, object))], true, committed(_)),
    kb_run(M, instance_of(E, object), [E], ok([[Name]])),
    kb_drop(M).

:- end_tests(queries).
