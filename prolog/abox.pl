/** <module> ABox: instances and their inferred types (thesis 4.1, Def. 4.1)

instance_of/2 facts in the KB module M are the asserted (direct) memberships; type_of/3
infers every class of an instance through the hierarchy of sandy_tbox.
*/
:- module(sandy_abox,
          [ type_of/3,             % +M, ?Entity, ?Class
            instance/2,            % +M, ?Entity
            most_specific/3        % +M, +Entity, -Classes
          ]).

:- use_module(tbox, [kind_of/3, subclass_of/3]).

%! type_of(+M, ?Entity, ?Class) is nondet.
%  Entity is an instance of Class or of one of its subclasses.  Each (Entity, Class) pair is
%  returned once; with Entity unbound the entities come in standard order.
type_of(M, E, C) :-
    (   nonvar(E)
    ->  findall(C0, (M:instance_of(E, D), kind_of(M, D, C0)), Cs0),
        sort(Cs0, Cs),
        member(C, Cs)
    ;   nonvar(C)
    ->  findall(E0, ( kind_of(M, D, C), M:instance_of(E0, D) ), Es0),
        sort(Es0, Es),
        member(E, Es)
    ;   distinct(E-C, (M:instance_of(E, D), kind_of(M, D, C)))
    ).

%! instance(+M, ?Entity) is nondet.
%  Entity has at least one asserted class (each entity once).
instance(M, E) :-
    (   nonvar(E)
    ->  once(M:instance_of(E, _))
    ;   distinct(E, M:instance_of(E, _))
    ).

%! most_specific(+M, +Entity, -Classes) is det.
%  The asserted classes of Entity that are not a superclass of another asserted class.
most_specific(M, E, Cs) :-
    findall(C, M:instance_of(E, C), All),
    findall(C, ( member(C, All),
                 \+ ( member(D, All), D \== C, subclass_of(M, D, C) ) ), Cs0),
    sort(Cs0, Cs).
