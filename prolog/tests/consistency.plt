/** <module> Tests of the consistency rules (consistency.pl) and transactions (sandy.pl)
*/
:- use_module('../sandy').
:- use_module('../consistency').

:- begin_tests(consistency).

kinds(M, Changes, Kinds) :-
    kb_apply(M, Changes, true, rolled_back(Vs)),
    findall(K, member(v(K, _, _), Vs), Kinds0), sort(Kinds0, Kinds).

test(fresh_kb_is_consistent) :-
    kb_new(M), violations(M, []), kb_drop(M).

test(unknown_class) :-
    kb_new(M), kinds(M, [tell(instance_of(x, nonexistent))], [unknown_class]), kb_drop(M).

test(is_a_cycle) :-
    kb_new(M),
    kinds(M, [tell(is_a(a, object)), tell(is_a(b, a)), tell(is_a(a, b))], Kinds),
    memberchk(is_a_cycle, Kinds), kb_drop(M).

test(disjoint_instance) :-
    kb_new(M),
    kb_apply(M, [tell(disjoint(location, object))], true, committed(_)),
    kinds(M, [tell(instance_of(x, room)), tell(instance_of(x, object))], [disjoint_instance]),
    kb_drop(M).

test(class_conflict) :-
    kb_new(M),
    kb_apply(M, [tell(is_a(table, object)), tell(is_a(side_table, table)),
                 tell(is_a(radio, object)), tell(instance_of(t, side_table))], true, committed(_)),
    kinds(M, [tell(instance_of(t, radio))], [class_conflict]),
    % a more general or a more specific class is no conflict
    kb_apply(M, [tell(instance_of(t, table))], true, committed(_)),
    kb_apply(M, [tell(instance_of(u, table)), tell(instance_of(u, side_table))], true, committed(_)),
    violations(M, []),
    % unchecked, the conflict is there for the full check to find
    kb_apply(M, [tell(instance_of(w, radio)), tell(instance_of(w, side_table))], false, committed(_)),
    violations(M, [violation(class_conflict, [w, radio, side_table])]),
    kb_drop(M).

test(class_conflict_when_a_class_link_goes) :-
    kb_new(M),
    kb_apply(M, [tell(is_a(table, object)), tell(is_a(side_table, table)),
                 tell(instance_of(t, side_table)), tell(instance_of(t, table))], true, committed(_)),
    kinds(M, [retract(is_a(side_table, table)), tell(is_a(side_table, object))], [class_conflict]),
    kb_drop(M).

test(domain_and_range) :-
    kb_new(M),
    kb_apply(M, [tell(instance_of(r, room)), tell(instance_of(o, object))], true, committed(_)),
    kinds(M, [tell(connects(o, r))], [domain]),
    kinds(M, [tell(at(o, o))], [range]),
    kb_drop(M).

test(functional) :-
    kb_new(M),
    kb_apply(M, [tell(instance_of(r1, room)), tell(instance_of(r2, room)),
                 tell(instance_of(o, object))], true, committed(_)),
    kinds(M, [tell(at(o, r1)), tell(at(o, r2))], [functional]),
    kb_drop(M).

test(multiple_supports) :-
    kb_new(M),
    kb_apply(M, [tell(instance_of(a, object)), tell(instance_of(b, object)),
                 tell(instance_of(c, object))], true, committed(_)),
    kinds(M, [tell(on(a, b)), tell(in(a, c))], [multiple_supports]),
    kb_drop(M).

test(support_cycle) :-
    kb_new(M),
    kb_apply(M, [tell(instance_of(a, object)), tell(instance_of(b, object)),
                 tell(instance_of(c, object)), tell(on(a, b)), tell(in(b, c))], true,
             committed(_)),
    kinds(M, [tell(on(c, a))], [support_cycle]),
    violations(M, []),
    kb_drop(M).

test(support_cycle_in_full_check, [Cycle == [a, b]]) :-
    kb_new(M),
    kb_apply(M, [tell(instance_of(a, object)), tell(instance_of(b, object)),
                 tell(on(a, b)), tell(on(b, a))], false, committed(_)),
    violation(M, support_cycle, [Cycle]),
    kb_drop(M).

test(contradiction) :-
    kb_new(M),
    kb_apply(M, [tell(instance_of(a, object)), tell(instance_of(b, object)),
                 tell(not_on(a, b))], true, committed(_)),
    kinds(M, [tell(on(a, b))], [contradiction]),
    kb_drop(M).

test(rollback_leaves_facts_as_before) :-
    kb_new(M),
    kb_facts(M, Before),
    kb_apply(M, [tell(is_a(gizmo, object)), tell(instance_of(g, gizmo)),
                 tell(on(g, nowhere))], true, rolled_back(_)),
    kb_facts(M, After),
    Before == After,
    kb_drop(M).

test(violation_in_words) :-
    kb_new(M),
    kb_apply(M, [tell(instance_of(x, nonexistent))], true, rolled_back([v(_, _, Text)])),
    once(sub_string(Text, _, _, _, "nonexistent is not a known class")),
    kb_drop(M).

test(incremental_equals_full) :-
    kb_new(M),
    kb_apply(M, [tell(instance_of(a, object)), tell(instance_of(r, room)),
                 tell(on(a, r)), tell(in(a, a)), tell(at(a, a))], false, committed(Eff)),
    check_changes(M, Eff, Inc),
    violations(M, Full),
    Inc == Full,
    kb_drop(M).

:- end_tests(consistency).
