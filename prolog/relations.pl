/** <module> Relations: declarations, stored predicates, and the query allow-list (thesis 4.1.1)

A KB module M stores facts of a fixed set of predicates (stored_predicate/2), of the
declared binary relations (M:relation(Name, Domain, Range), built-in ones included) and of
properties: any other binary `Key(Entity, Value)` is stored as M:prop(Entity, Key, Value),
so that `color(platform_a, yellow)` can be told and asked without declaring `color/2`.

Names are checked (safe_name/1: `[a-z][a-z0-9_]*`, not reserved) before a predicate is
declared; no text is ever turned into code: queries are translated by query_goal/3, which
admits control constructs, a few side-effect-free built-ins and the KB's own predicates,
and raises a permission error for anything else.
*/
:- module(sandy_relations,
          [ relations_init/1,          % +M
            builtin_relation/4,        % ?Name, ?Domain, ?Range, ?Functional
            stored_predicate/2,        % ?Name, ?Arity
            reserved_name/1,           % ?Name
            reserved_binary/1,         % ?Name
            safe_name/1,               % +Atom
            is_relation/2,             % +M, +Name
            declare_relation_pred/2,   % +M, +Name
            canonical_fact/3,          % +M, +Fact0, -Fact
            support_relation/1,        % ?Name
            negative_relation/2,       % ?Negative, ?Positive
            query_goal/3               % +M, +Goal0, -Goal
          ]).

:- use_module(tbox, [subclass_of/3, kind_of/3, class/2]).
:- use_module(abox, [type_of/3, instance/2]).
:- use_module(library(error), [must_be/2, permission_error/3, instantiation_error/1,
                                domain_error/2, type_error/2]).

%! builtin_relation(?Name, ?Domain, ?Range, ?Functional) is nondet.
%  The relations of the basic semantic map with their domain and range (`class` as a range
%  means the value is a class, not an instance).  Functional is `true` or `false`.
builtin_relation(connects, connecting_architecture, location, false).
builtin_relation(has_affordance, physical_thing, affordance, false).
builtin_relation(on, physical_thing, physical_thing, false).
builtin_relation(in, physical_thing, physical_thing, false).
builtin_relation(held_by, physical_thing, physical_thing, true).
builtin_relation(at, physical_thing, location, true).
builtin_relation(usually_stores, physical_thing, class, false).
builtin_relation(not_on, physical_thing, physical_thing, false).
builtin_relation(not_in, physical_thing, physical_thing, false).

%! support_relation(?Name) is nondet.
%  Relations that place an object: an object is on, in or held by at most one thing.
support_relation(on).
support_relation(in).
support_relation(held_by).

%! negative_relation(?Negative, ?Positive) is nondet.
%  Negative observations ("looked for X on A and it was not there").
negative_relation(not_on, on).
negative_relation(not_in, in).

%! stored_predicate(?Name, ?Arity) is nondet.
%  Predicates stored as facts in every KB module besides the declared relations.
stored_predicate(is_a, 2).
stored_predicate(instance_of, 2).
stored_predicate(prop, 3).
stored_predicate(relation, 3).
stored_predicate(functional, 1).
stored_predicate(disjoint, 2).
stored_predicate(lexical_reference, 2).
stored_predicate(pose, 4).
stored_predicate(extent, 3).

%! reserved_name(?Name) is nondet.
%  Names that cannot be relations or property keys.
reserved_name(N) :- stored_predicate(N, _).
reserved_name(N) :- derived_predicate(N, _).
reserved_name(N) :- safe_builtin(N, _).
reserved_name(N) :- control(N, _).
reserved_name(class).
reserved_name(literal).

%! reserved_binary(?Name) is nondet.
%  Names whose binary goal means something else than a property: `Key(E, V)` with such a
%  name is not read as prop(E, Key, V) (prop/3 itself still stores any key).
reserved_binary(N) :- stored_predicate(N, 2).
reserved_binary(N) :- derived_predicate(N, 2).
reserved_binary(N) :- safe_builtin(N, 2).
reserved_binary(N) :- control(N, 2).

derived_predicate(subclass_of, 2).
derived_predicate(kind_of, 2).
derived_predicate(type_of, 2).
derived_predicate(class, 1).
derived_predicate(instance, 1).
derived_predicate(property, 3).
derived_predicate(violation, 2).
derived_predicate(consistent, 0).
derived_predicate(bounding_box, 5).
derived_predicate(position, 3).
derived_predicate(overlaps, 2).
derived_predicate(affordance, 3).
derived_predicate(supported_by, 2).

%! relations_init(+M) is det.
%  Declares the stored predicates and the built-in relations of a new KB module M.
relations_init(M) :-
    forall(( stored_predicate(N, A), N \== is_a ), dynamic(M:N/A)),
    forall(builtin_relation(N, D, R, F),
           ( declare_relation_pred(M, N),
             assertz(M:relation(N, D, R)),
             ( F == true -> assertz(M:functional(N)) ; true ) )).

%! safe_name(+Atom) is semidet.
%  Atom matches `[a-z][a-z0-9_]*`.
safe_name(A) :-
    atom(A),
    atom_codes(A, [C|Cs]),
    C >= 0'a, C =< 0'z,
    forall(member(X, Cs), name_code(X)).

name_code(X) :- X >= 0'a, X =< 0'z, !.
name_code(X) :- X >= 0'0, X =< 0'9, !.
name_code(0'_).

%! is_relation(+M, +Name) is semidet.
is_relation(M, N) :- atom(N), once(M:relation(N, _, _)).

%! declare_relation_pred(+M, +Name) is det.
%  Makes M:Name/2 a dynamic predicate; Name must be safe and not reserved.
declare_relation_pred(M, N) :-
    must_be(atom, N),
    (   safe_name(N) -> true ; domain_error(relation_name, N) ),
    (   reserved_name(N) -> permission_error(declare, relation, N) ; true ),
    dynamic(M:N/2).

%! canonical_fact(+M, +Fact0, -Fact) is det.
%  The stored form of a fact to tell or a pattern to retract: stored predicates and
%  declared relations as they are, any other binary `Key(E, V)` as prop(E, Key, V).
%  Raises a permission error for derived predicates and a domain error otherwise.
canonical_fact(_, F, _) :- var(F), !, instantiation_error(F).
canonical_fact(_, F, F) :- callable(F), functor(F, N, A), stored_predicate(N, A), !,
    check_stored(F).
canonical_fact(M, F, F) :- compound(F), compound_name_arity(F, N, 2), is_relation(M, N), !.
canonical_fact(_, F, _) :- callable(F), functor(F, N, A), derived_predicate(N, A), !,
    permission_error(modify, derived_predicate, N/A).
canonical_fact(_, F, prop(E, N, V)) :-
    compound(F), compound_name_arguments(F, N, [E, V]),
    safe_name(N), \+ reserved_binary(N), !.
canonical_fact(_, F, _) :-
    (   callable(F) -> functor(F, N, A), domain_error(kb_fact, N/A)
    ;   type_error(kb_fact, F)
    ).

check_stored(is_a(C, D)) :- !, class_arg(C), class_arg(D).
check_stored(instance_of(_, C)) :- !, class_arg(C).
check_stored(prop(_, K, _)) :- !,
    (   var(K) -> true
    ;   safe_name(K) -> true
    ;   domain_error(property_key, K)
    ).
check_stored(relation(N, D, R)) :- !,
    (   var(N) -> true
    ;   safe_name(N), \+ reserved_name(N) -> true
    ;   domain_error(relation_name, N)
    ),
    class_arg(D), range_arg(R).
check_stored(disjoint(C, D)) :- !, class_arg(C), class_arg(D).
check_stored(_).

class_arg(C) :- var(C), !.
class_arg(C) :- safe_name(C), !.
class_arg(C) :- domain_error(class_name, C).

range_arg(R) :- ( var(R) ; R == class ; R == literal ), !.
range_arg(R) :- class_arg(R).

%! query_goal(+M, +Goal0, -Goal) is det.
%  Translates a read-only query over KB M into a callable goal.  Raises
%  permission_error(call, predicate, Name/Arity) for anything not allow-listed.  While the
%  global variable `sandy_strict_query` is `true`, a property goal `Key(E, V)` whose key no
%  entity has raises an existence error instead of failing (a typo in a test expectation).
query_goal(_, G, _) :- var(G), !, instantiation_error(G).
query_goal(M, (A, B), (GA, GB)) :- !, query_goal(M, A, GA), query_goal(M, B, GB).
query_goal(M, (A ; B), (GA ; GB)) :- !, query_goal(M, A, GA), query_goal(M, B, GB).
query_goal(M, (A -> B), (GA -> GB)) :- !, query_goal(M, A, GA), query_goal(M, B, GB).
query_goal(M, (A *-> B), (GA *-> GB)) :- !, query_goal(M, A, GA), query_goal(M, B, GB).
query_goal(M, \+ A, \+ GA) :- !, query_goal(M, A, GA).
query_goal(M, not(A), \+ GA) :- !, query_goal(M, A, GA).
query_goal(M, once(A), once(GA)) :- !, query_goal(M, A, GA).
query_goal(M, forall(A, B), forall(GA, GB)) :- !, query_goal(M, A, GA), query_goal(M, B, GB).
query_goal(M, findall(T, A, L), findall(T, GA, L)) :- !, query_goal(M, A, GA).
query_goal(M, aggregate_all(S, A, R), aggregate_all(S, GA, R)) :- !,
    aggregate_spec(S), query_goal(M, A, GA).
query_goal(_, G, G) :- callable(G), functor(G, N, A), safe_builtin(N, A), !, check_builtin(G).
query_goal(M, G, Q) :- callable(G), kb_goal(M, G, Q), !.
query_goal(_, G, _) :-
    (   callable(G)
    ->  functor(G, N, A),
        throw(error(permission_error(call, predicate, N/A),
                    context(_, 'not a predicate of the knowledge base or an allowed built-in')))
    ;   type_error(callable, G)
    ).

control(',', 2). control(';', 2). control('->', 2). control('*->', 2). control('\\+', 1).
control(not, 1). control(once, 1). control(forall, 2). control(findall, 3).
control(aggregate_all, 3).

aggregate_spec(S) :- var(S), !, instantiation_error(S).
aggregate_spec(count) :- !.
aggregate_spec(S) :- compound(S), compound_name_arity(S, N, 1),
    memberchk(N, [count, sum, max, min, bag, set]), !.
aggregate_spec(S) :- domain_error(aggregate_spec, S).

safe_builtin(true, 0). safe_builtin(fail, 0). safe_builtin(false, 0).
safe_builtin(=, 2). safe_builtin(\=, 2). safe_builtin(==, 2). safe_builtin(\==, 2).
safe_builtin(@<, 2). safe_builtin(@>, 2). safe_builtin(@=<, 2). safe_builtin(@>=, 2).
safe_builtin(<, 2). safe_builtin(>, 2). safe_builtin(=<, 2). safe_builtin(>=, 2).
safe_builtin(=:=, 2). safe_builtin(=\=, 2).
safe_builtin(member, 2). safe_builtin(memberchk, 2).
safe_builtin(atom, 1). safe_builtin(number, 1). safe_builtin(integer, 1).
safe_builtin(float, 1). safe_builtin(string, 1). safe_builtin(var, 1).
safe_builtin(nonvar, 1). safe_builtin(ground, 1). safe_builtin(is_list, 1).

% Arithmetic comparisons take numbers or variables only: no expression is evaluated, so a
% query cannot make the engine compute something huge.
check_builtin(G) :-
    functor(G, N, 2), memberchk(N, [<, >, =<, >=, =:=, =\=]), !,
    G =.. [_, A, B], plain_number(A), plain_number(B).
check_builtin(_).

plain_number(X) :- ( var(X) ; number(X) ), !.
plain_number(X) :- type_error(number, X).

% The KB's own predicates.
kb_goal(M, G, M:G) :- functor(G, N, A), stored_predicate(N, A), !.
kb_goal(M, subclass_of(C, D), sandy_tbox:subclass_of(M, C, D)) :- !.
kb_goal(M, kind_of(C, D), sandy_tbox:kind_of(M, C, D)) :- !.
kb_goal(M, type_of(E, C), sandy_abox:type_of(M, E, C)) :- !.
kb_goal(M, class(C), sandy_tbox:class(M, C)) :- !.
kb_goal(M, instance(E), sandy_abox:instance(M, E)) :- !.
kb_goal(M, property(E, K, V), M:prop(E, K, V)) :- !.
kb_goal(M, violation(K, D), sandy_consistency:violation(M, K, D)) :- !.
kb_goal(M, consistent, \+ sandy_consistency:violation(M, _, _)) :- !.
kb_goal(M, bounding_box(E, X0, Y0, X1, Y1), sandy_spatial:bounding_box(M, E, X0, Y0, X1, Y1)) :- !.
kb_goal(M, position(E, X, Y), sandy_spatial:position(M, E, X, Y)) :- !.
kb_goal(M, overlaps(A, B), sandy_spatial:overlaps(M, A, B)) :- !.
kb_goal(M, affordance(E, A, P), sandy_affordance:affordance(M, E, A, P)) :- !.
kb_goal(M, supported_by(X, S), sandy_consistency:supported_by(M, X, S)) :- !.
kb_goal(M, G, M:G) :- compound(G), compound_name_arity(G, N, 2), is_relation(M, N), !.
kb_goal(M, G, M:prop(E, N, V)) :-
    compound(G), compound_name_arguments(G, N, [E, V]),
    safe_name(N), \+ reserved_binary(N),
    (   nb_current(sandy_strict_query, true), \+ M:prop(_, N, _)
    ->  throw(error(existence_error(procedure, N/2),
                    context(_, 'not a relation, and no entity has this property')))
    ;   true
    ).
