/** <module> Runs every plunit test file of the Sandy knowledge base.

Loaded by `make test`: swipl -g "consult('prolog/tests/tests.pl'), run_tests" -t halt
*/
:- use_module(library(plunit)).
:- prolog_load_context(directory, Dir),
   directory_file_path(Dir, '*.plt', Pattern),
   expand_file_name(Pattern, Files),
   forall(member(F, Files), load_test_files_from(F)).

load_test_files_from(File) :- consult(File).
