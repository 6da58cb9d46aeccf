/* static_threads.c - a program linked as qcar is (statically, libgfortran
 * inside) that uses one thread and LAPACK and nothing else of POSIX
 * threads, then exits.  libgfortran calls the thread functions through
 * weak references once the program has threads; any of them that nothing
 * else pulled into the link is address 0, and the Fortran run-time called
 * it while closing its units at exit (a crash that bench_sweep met).  The
 * Makefile links them all (GTHREAD_SYMS); this program exits 0 when it
 * does. */
#include <pthread.h>
#include <stdio.h>

#include "qcar.h"

static void *modes(void *arg)
{
	qcar_modes_workspace *ws = qcar_modes_workspace_alloc();
	qcar_model model;
	qcar_modes out;
	const qcar_vehicle v = qcar_vehicle_table1();
	*(qcar_status *)arg = !ws ? QCAR_ENOMEM
	                    : qcar_model_init(&model, &v) != QCAR_OK ? QCAR_EINVAL
	                    : qcar_modes_compute(&model, &out, ws);
	qcar_modes_workspace_free(ws);
	return NULL;
}

int main(void)
{
	qcar_status st = QCAR_EINVAL;
	pthread_t t;
	if (pthread_create(&t, NULL, modes, &st) != 0 || pthread_join(t, NULL) != 0)
		return 1;
	if (st != QCAR_OK) {
		fprintf(stderr, "static_threads: %s\n", qcar_strerror(st));
		return 1;
	}
	return 0;
}
