/* lab.h - the commands for users with lab data (methods.md §8): fit-strand,
 * identify and predict. Each takes the arguments after the command name and
 * returns the process exit code (0 result, 1 error, 2 invalid input or
 * usage, 3 no answer), printing to the terminal like the rest of the CLI. */
#ifndef NETFRAC_CLI_LAB_H
#define NETFRAC_CLI_LAB_H

int nf_cli_fit_strand(int argc, char **argv);
int nf_cli_identify(int argc, char **argv);
int nf_cli_predict(int argc, char **argv);

#endif
