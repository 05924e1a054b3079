/** <module> Tests of what cannot be both (tbox.pl basic_disjoint/2, default_disjoint/2,
disjoint_pair/3) through the consistency check (consistency.pl) and its words (messages.pl)
*/
:- use_module('../sandy').
:- use_module('../tbox').
:- use_module('../consistency').
:- use_module('../messages').

:- begin_tests(disjoint).

refused(M, Changes, Vs) :-
    kb_apply(M, Changes, true, rolled_back(Vs)).

disjoint_reasons(Vs, Pairs) :-
    findall(A-B, member(v(disjoint_instance, [_, A, B], _), Vs), Ps0), sort(Ps0, Pairs).

test(the_kinds_of_physical_thing_exclude_each_other) :-
    forall(member(A-B, [person-object, object-person, person-robot, location-object,
                        connecting_architecture-person, robot-location]),
           ( basic_disjoint(A, B) ; basic_disjoint(B, A) )),
    \+ basic_disjoint(object, object),
    \+ basic_disjoint(room, location).

test(a_person_is_not_a_mug, [Pairs == [object-person]]) :-
    kb_new(M),
    kb_apply(M, [tell(is_a(mug, object)), tell(instance_of(marta, person))], true,
             committed(_)),
    refused(M, [tell(instance_of(marta, mug))], Vs),
    disjoint_reasons(Vs, Pairs),
    \+ type_of(M, marta, mug),
    kb_drop(M).

test(a_platform_is_not_a_person) :-
    kb_new(M),
    kb_apply(M, [tell(is_a(furniture, object)), tell(is_a(platform, furniture)),
                 tell(instance_of(platform_a, platform))], true, committed(_)),
    refused(M, [tell(instance_of(platform_a, person))], Vs),
    disjoint_reasons(Vs, [object-person]),
    kb_drop(M).

test(a_class_under_person_and_object_is_refused) :-
    kb_new(M),
    refused(M, [tell(is_a(cyborg, person)), tell(is_a(cyborg, object))], Vs),
    memberchk(v(disjoint_class, [cyborg, object, person], _), Vs),
    kb_drop(M).

test(furniture_is_not_a_portable_object_by_default) :-
    kb_new(M),
    kb_apply(M, [tell(is_a(furniture, object)), tell(is_a(portable_object, object)),
                 tell(instance_of(t1, furniture))], true, committed(_)),
    refused(M, [tell(instance_of(t1, portable_object))], Vs),
    disjoint_reasons(Vs, [furniture-portable_object]),
    violations(M, []),
    kb_drop(M).

test(unless_a_class_says_so) :-
    kb_new(M),
    kb_apply(M, [tell(is_a(furniture, object)), tell(is_a(portable_object, object)),
                 tell(is_a(folding_chair, furniture)), tell(is_a(folding_chair, portable_object)),
                 tell(instance_of(c1, folding_chair))], true, committed(_)),
    \+ disjoint_pair(M, furniture, portable_object),
    violations(M, []),
    kb_drop(M).

test(a_default_pair_needs_both_classes) :-
    kb_new(M),
    kb_apply(M, [tell(is_a(furniture, object))], true, committed(_)),
    \+ disjoint_pair(M, furniture, _),
    kb_drop(M).

test(incremental_and_full_checks_agree) :-
    kb_new(M),
    kb_apply(M, [tell(is_a(furniture, object)), tell(is_a(tool, object)),
                 tell(instance_of(x, furniture)), tell(instance_of(x, tool)),
                 tell(instance_of(p, person)), tell(instance_of(p, room))], false,
             committed(_)),
    violations(M, Full),
    findall(A-B, member(violation(disjoint_instance, [_, A, B]), Full), Ps0), sort(Ps0, Ps),
    Ps == [furniture-tool, location-person],
    kb_drop(M).

test(the_reason_says_how_to_allow_it) :-
    violation_text(disjoint_instance, [t1, furniture, portable_object], T1),
    once(sub_string(T1, _, _, _, "unless a class is declared under both")),
    violation_text(disjoint_instance, [marta, object, person], T2),
    once(sub_string(T2, _, _, _, "marta cannot be both a object and a person")).

:- end_tests(disjoint).
