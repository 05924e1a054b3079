/** <module> Messages: Sandy's knowledge base explains itself in words

violation_text/3 turns a violation into one English sentence; error_text/2 renders any
Prolog exception as its standard message.  Also hooks prolog:message//1 for sandy(...)
terms so that print_message/2 shows the same sentences.
*/
:- module(sandy_messages,
          [ violation_text/3,          % +Kind, +Details, -Text
            error_text/2               % +Error, -Text
          ]).

:- use_module(tbox, [default_disjoint/2]).

:- multifile prolog:message//1.

prolog:message(sandy(violation(Kind, Details))) -->
    { violation_text(Kind, Details, Text) },
    [ '~s'-[Text] ].

%! violation_text(+Kind, +Details, -Text:string) is det.
violation_text(Kind, Details, Text) :-
    (   catch(phrase(violation_words(Kind, Details), Codes), _, fail)
    ->  string_codes(Text, Codes)
    ;   format(string(Text), "violation ~q: ~q", [Kind, Details])
    ).

violation_words(unknown_class, [C, Use]) -->
    fmt("~w is not a known class (used in ~q); every class must lead to thing through is_a",
        [C, Use]).
violation_words(is_a_cycle, [Cs]) -->
    { atomic_list_concat(Cs, ', ', L) },
    fmt("the classes ~w form an is_a cycle", [L]).
violation_words(disjoint_class, [C, A, B]) -->
    fmt("the class ~w is under both ~w and ~w, which are disjoint", [C, A, B]).
violation_words(disjoint_instance, [E, A, B]) -->
    { default_disjoint(A, B) }, !,
    fmt("~w cannot be both a ~w and a ~w: the classes are disjoint unless a class is declared under both (is_a(C, ~w) and is_a(C, ~w))",
        [E, A, B, A, B]).
violation_words(disjoint_instance, [E, A, B]) -->
    fmt("~w cannot be both a ~w and a ~w: the classes are disjoint", [E, A, B]).
violation_words(class_conflict, [E, A, B]) -->
    fmt("~w cannot be both a ~w and a ~w: a thing has one class, which a label may only refine",
        [E, A, B]).
violation_words(domain, [N, S, O, D]) -->
    fmt("~w(~w, ~w): ~w is not known to be a ~w (the domain of ~w)", [N, S, O, S, D, N]).
violation_words(range, [N, S, O, class]) --> !,
    fmt("~w(~w, ~w): ~w is not a known class (the range of ~w)", [N, S, O, O, N]).
violation_words(range, [N, S, O, R]) -->
    fmt("~w(~w, ~w): ~w is not known to be a ~w (the range of ~w)", [N, S, O, O, R, N]).
violation_words(functional, [N, S, Vs]) -->
    { atomic_list_concat(Vs, ', ', L) },
    fmt("~w has more than one ~w (~w), but ~w allows only one", [S, N, L, N]).
violation_words(multiple_supports, [X, Facts]) -->
    { maplist(term_words, Facts, Ws), atomic_list_concat(Ws, ' and ', L) },
    fmt("~w cannot be at two places at once: ~w", [X, L]).
violation_words(support_cycle, [Xs]) -->
    { atomic_list_concat(Xs, ', ', L) },
    fmt("~w would support one another in a circle: nothing can stand on what stands on it", [L]).
violation_words(contradiction, [Neg, X, S]) -->
    { negative_relation_word(Neg, Pos) },
    fmt("~w is said to be ~w ~w, but it was looked for there and not found", [X, Pos, S]).

negative_relation_word(not_on, on).
negative_relation_word(not_in, in).

term_words(T, W) :-
    T =.. [N, A, B], !, format(atom(W), "~w ~w ~w", [A, N, B]).
term_words(T, W) :- format(atom(W), "~w", [T]).

fmt(Format, Args, Codes, Tail) :-
    format(codes(Codes, Tail), Format, Args).

%! error_text(+Error, -Text:string) is det.
%  The standard SWI-Prolog message for Error, without the trailing newline.
error_text(E, Text) :-
    (   catch('$messages':translate_message(E, Lines, []), _, fail)
    ->  with_output_to(string(S0), print_message_lines(current_output, '', Lines)),
        split_string(S0, "", "\n ", [Text])
    ;   format(string(Text), "~q", [E])
    ).
