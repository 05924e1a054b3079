/** <module> TBox: the basic concept hierarchy of a semantic map (thesis 4.1, Def. 4.1, Fig. 4.1/4.2)

Every knowledge base lives in its own module M (see sandy.pl); the predicates here take M
as their first argument and read the dynamic facts M:is_a/2 (direct subclass relation,
declared `incremental` so that the tabled closure stays correct after every assert and
retract, inside transactions too).

The basic hierarchy (Fig. 4.1, Fig. 4.2), with Sandy's choices:

```
thing
|-- physical_thing
|   |-- location                  room
|   |-- object
|   |-- connecting_architecture   door, wall
|   |-- person
|   `-- robot
`-- abstract_thing
    |-- affordance
    `-- spatial_abstraction       (P_s, Def. 4.2)
        |-- size
        |-- position
        `-- shape                 bounding_box
```

What cannot be both (basic_disjoint/2): physical_thing and abstract_thing; the kinds of
physical thing -- location, object (an artefact), connecting_architecture, person, robot --
pairwise (a person is not a mug, a platform is not a person, a room is not a box); the kinds
of abstract thing, affordance and spatial_abstraction.  Beyond the basic classes,
default_disjoint/2 lists classes people expect to exclude each other (furniture is not a
portable_object, nor a tool); such a pair holds in every KB that has both classes *unless a
class says so*: a class declared under both (`is_a(folding_chair, furniture)`,
`is_a(folding_chair, portable_object)`) lifts it.  disjoint_pair/3 is the pair in force in
a KB, the basic ones, the declared ones (disjoint/2 facts) and the defaults.

`wall` is connecting architecture: the structure between locations (walls separate the
locations that doors connect), not a movable object.  `furniture`, `container` and the like
are not basic; scenarios declare them (e.g. `is_a(furniture, object)`).

subclass_of/3 is the *strict* transitive closure of is_a/2 (not reflexive: a class is not
its own subclass unless the hierarchy has a cycle, which is a violation); kind_of/3 is the
reflexive version.
*/
:- module(sandy_tbox,
          [ basic_is_a/2,          % ?Class, ?Parent
            basic_class/1,         % ?Class
            basic_disjoint/2,      % ?Class1, ?Class2
            default_disjoint/2,    % ?Class1, ?Class2
            disjoint_pair/3,       % +M, ?Class1, ?Class2
            tbox_init/1,           % +M
            class/2,               % +M, ?Class
            is_class/2,            % +M, +Class
            subclass_of/3,         % +M, ?Class, ?Super
            kind_of/3,             % +M, ?Class, ?Super
            root_class/1           % ?Class
          ]).

:- table ancestor_/3 as incremental.
:- table descendant_/3 as incremental.

%! root_class(?Class) is semidet.
%  The root of the hierarchy: `thing`.
root_class(thing).

%! basic_is_a(?Class, ?Parent) is nondet.
%  The direct subclass links of the basic concept hierarchy (Fig. 4.1).
basic_is_a(physical_thing, thing).
basic_is_a(abstract_thing, thing).
basic_is_a(location, physical_thing).
basic_is_a(object, physical_thing).
basic_is_a(connecting_architecture, physical_thing).
basic_is_a(person, physical_thing).
basic_is_a(robot, physical_thing).
basic_is_a(room, location).
basic_is_a(door, connecting_architecture).
basic_is_a(wall, connecting_architecture).
basic_is_a(affordance, abstract_thing).
basic_is_a(spatial_abstraction, abstract_thing).
basic_is_a(size, spatial_abstraction).
basic_is_a(position, spatial_abstraction).
basic_is_a(shape, spatial_abstraction).
basic_is_a(bounding_box, shape).

%! basic_disjoint(?Class1, ?Class2) is nondet.
%  Disjoint classes of the basic hierarchy: nothing is both physical and abstract, and
%  the kinds of physical thing (and of abstract thing) exclude each other.
basic_disjoint(physical_thing, abstract_thing).
basic_disjoint(A, B) :-
    member(Parent, [physical_thing, abstract_thing]),
    findall(C, basic_is_a(C, Parent), Kinds),
    append(_, [A|Rest], Kinds),
    member(B, Rest).

%! default_disjoint(?Class1, ?Class2) is nondet.
%  Classes that are not basic but that people expect to exclude each other; in force in a
%  KB that has both classes unless a class of it is declared under both.
default_disjoint(furniture, portable_object).
default_disjoint(furniture, tool).

%! disjoint_pair(+M, ?Class1, ?Class2) is nondet.
%  Class1 and Class2 are disjoint in M: declared (disjoint/2, the basic pairs included) or
%  a default pair of two classes of M that no class of M is under both of.
disjoint_pair(M, A, B) :-
    M:disjoint(A, B).
disjoint_pair(M, A, B) :-
    default_disjoint(A, B),
    \+ M:disjoint(A, B),
    is_class(M, A), is_class(M, B),
    \+ ( kind_of(M, C, A), kind_of(M, C, B) ).

%! basic_class(?Class) is nondet.
%  A class of the basic concept hierarchy.
basic_class(C) :- root_class(C).
basic_class(C) :- basic_is_a(C, _).

%! tbox_init(+M) is det.
%  Declares M:is_a/2 (incremental) and asserts the basic hierarchy into M.
tbox_init(M) :-
    dynamic([M:is_a/2], [incremental(true)]),
    dynamic([M:disjoint/2]),
    forall(basic_is_a(C, P), assertz(M:is_a(C, P))),
    forall(basic_disjoint(C, D), assertz(M:disjoint(C, D))).

%! class(+M, ?Class) is nondet.
%  Class is a class of M: the root or anything with a parent (each once).
class(_, C) :- root_class(C).
class(M, C) :-
    (   nonvar(C)
    ->  \+ root_class(C), once(M:is_a(C, _))
    ;   distinct(C, (M:is_a(C, _), \+ root_class(C)))
    ).

%! is_class(+M, +Class) is semidet.
is_class(M, C) :- once(class(M, C)).

%! subclass_of(+M, ?Class, ?Super) is nondet.
%  Super is a proper ancestor of Class (transitive closure of is_a/2, not reflexive).
subclass_of(M, C, D) :-
    (   nonvar(C), nonvar(D)
    ->  once(ancestor_(M, C, D))
    ;   nonvar(C)
    ->  ancestor_(M, C, D)
    ;   nonvar(D)
    ->  descendant_(M, D, C)
    ;   class(M, C), ancestor_(M, C, D)
    ).

%! kind_of(+M, ?Class, ?Super) is nondet.
%  Class is Super or one of its subclasses.
kind_of(M, C, D) :-
    (   nonvar(C), nonvar(D)
    ->  ( C == D -> true ; once(ancestor_(M, C, D)) )
    ;   nonvar(C)
    ->  ( D = C ; subclass_of(M, C, D), D \== C )
    ;   nonvar(D)
    ->  ( C = D ; subclass_of(M, C, D), C \== D )
    ;   class(M, C), ( D = C ; subclass_of(M, C, D), D \== C )
    ).

ancestor_(M, C, D) :- M:is_a(C, D).
ancestor_(M, C, E) :- M:is_a(C, D), ancestor_(M, D, E).

descendant_(M, D, C) :- M:is_a(C, D).
descendant_(M, E, C) :- M:is_a(X, E), descendant_(M, X, C).
