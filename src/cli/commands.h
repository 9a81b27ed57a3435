/* commands.h - the commands of the netfrac program (private to cli/), one
 * function each, listed with their synopses in main.c's command table. Each
 * takes the arguments after the command name and returns the process exit
 * code (args.h), printing to the terminal. */
#ifndef NETFRAC_CLI_COMMANDS_H
#define NETFRAC_CLI_COMMANDS_H

int cmd_run(int argc, char **argv);           /* cmd_run.c */
int cmd_strand(int argc, char **argv);        /* cmd_strand.c */
int cmd_decay(int argc, char **argv);         /* cmd_decay.c */
int cmd_sweep(int argc, char **argv);         /* cmd_sweep.c */
int cmd_converge(int argc, char **argv);      /* cmd_converge.c */
int cmd_fit(int argc, char **argv);           /* cmd_fit.c */
int cmd_figures(int argc, char **argv);       /* cmd_figures.c */
int cmd_export_lammps(int argc, char **argv); /* cmd_export.c */
int cmd_fit_strand(int argc, char **argv);    /* cmd_fit_strand.c */
int cmd_identify(int argc, char **argv);      /* cmd_identify.c */
int cmd_predict(int argc, char **argv);       /* cmd_predict.c */
int cmd_keys(int argc, char **argv);          /* cmd_keys.c */

#endif
