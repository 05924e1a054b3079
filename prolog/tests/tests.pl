/** <module> Runs every plunit test file of the Sandy knowledge base.

Loaded by `make test`:

    swipl -q -g "consult('prolog/tests/tests.pl'), run_tests" -t halt

Every `*.plt` file next to this one is loaded.  The command exits non-zero when a test
fails: run_tests/0 then fails, and so does the `-g` goal.  A test file that does not load
also fails the run (load errors raise instead of warning).
*/
:- use_module(library(plunit)).

%! load_test_file(+File) is det.
%  Loads one .plt file; an error while loading is fatal.
load_test_file(File) :-
    load_files(File, [if(not_loaded)]).

:- prolog_load_context(directory, Dir),
   directory_file_path(Dir, '*.plt', Pattern),
   expand_file_name(Pattern, Files),
   Files \== [],
   forall(member(F, Files), load_test_file(F)).
