/* commands.h - the commands of the netfrac program (private to cli/), one
 * function each. Each takes the arguments after the command name and returns
 * the process exit code (args.h), printing to the terminal. */
#ifndef NETFRAC_CLI_COMMANDS_H
#define NETFRAC_CLI_COMMANDS_H

int cmd_fit_strand(int argc, char **argv); /* cmd_fit_strand.c */
int cmd_identify(int argc, char **argv);   /* cmd_identify.c */
int cmd_predict(int argc, char **argv);    /* cmd_predict.c */

#endif
