/** <module> Tests of the basic concept hierarchy (tbox.pl) and the ABox types (abox.pl)
*/
:- use_module('../sandy').
:- use_module('../tbox').
:- use_module('../abox').

:- begin_tests(tbox).

test(basic_hierarchy_of_figure_4_1) :-
    kb_new(M),
    forall(member(C-D, [physical_thing-thing, abstract_thing-thing, location-physical_thing,
                        object-physical_thing, connecting_architecture-physical_thing,
                        person-physical_thing, affordance-abstract_thing]),
           M:is_a(C, D)),
    subclass_of(M, bounding_box, abstract_thing),
    kb_drop(M).

test(subclass_of_is_strict, [fail]) :-
    kb_new(M), subclass_of(M, object, object).

test(kind_of_is_reflexive) :-
    kb_new(M), once(kind_of(M, object, object)), kb_drop(M).

test(closure_follows_assert_and_retract) :-
    kb_new(M),
    assertz(M:is_a(furniture, object)),
    assertz(M:is_a(platform, furniture)),
    assertz(M:is_a(stand, platform)),
    subclass_of(M, stand, physical_thing),
    findall(C, subclass_of(M, C, furniture), Cs1), msort(Cs1, [platform, stand]),
    retract(M:is_a(platform, furniture)),
    \+ subclass_of(M, stand, furniture),
    findall(C, subclass_of(M, C, furniture), []),
    assertz(M:is_a(platform, location)),
    subclass_of(M, stand, location),
    kb_drop(M).

test(rollback_restores_the_closure) :-
    kb_new(M),
    catch(transaction(( assertz(M:is_a(gizmo, object)),
                        subclass_of(M, gizmo, thing),
                        throw(undo) )), undo, true),
    \+ subclass_of(M, gizmo, _),
    kb_drop(M).

test(type_of_through_the_hierarchy) :-
    kb_new(M),
    assertz(M:is_a(platform, object)),
    assertz(M:instance_of(pa, platform)),
    findall(C, type_of(M, pa, C), Cs),
    Cs == [object, physical_thing, platform, thing],
    findall(E, type_of(M, E, physical_thing), [pa]),
    kb_types(M, pa, [platform, object, physical_thing, thing]),
    kb_drop(M).

test(knowledge_bases_are_separate) :-
    kb_new(A), kb_new(B),
    assertz(A:is_a(gadget, object)),
    \+ subclass_of(B, gadget, _),
    kb_drop(A), kb_drop(B).

:- end_tests(tbox).
