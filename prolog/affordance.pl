/** <module> Affordances stored in the semantic map (thesis Remark 4.5, 5.2.1, Remark 5.7)

An affordance is an instance of `affordance` (or a subclass), attached to a physical thing
through has_affordance/2; its parameters -- signature, descriptors, any learned value -- are
properties prop(Affordance, Key, Value) of the affordance instance, so kbengine journals,
exports and loads them like any other fact.
*/
:- module(sandy_affordance,
          [ affordance/4,              % +M, ?Entity, ?Affordance, -Parameters
            affordance_parameters/3    % +M, +Affordance, -Parameters
          ]).

:- use_module(abox, [type_of/3]).

%! affordance(+M, ?Entity, ?Affordance, -Parameters) is nondet.
%  Entity has Affordance, an affordance instance with Parameters, a sorted list of
%  Key-Value pairs.
affordance(M, E, A, Params) :-
    M:has_affordance(E, A),
    type_of(M, A, affordance),
    affordance_parameters(M, A, Params).

%! affordance_parameters(+M, +Affordance, -Parameters) is det.
affordance_parameters(M, A, Params) :-
    findall(K-V, M:prop(A, K, V), Ps0),
    msort(Ps0, Params).
