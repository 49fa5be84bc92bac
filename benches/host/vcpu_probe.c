/*
 * A probe of the host, not of psmodel: whether the same work costs a thread more CPU time
 * when the other vCPU is busy too (benches/README.md, "Every core"). Three loops, each run
 * alone and then on two threads at once, with each thread's CPU time:
 *   - 12 independent AVX-512 FMAs per iteration (bound by the FMA ports' throughput);
 *   - the same with AVX2;
 *   - a chain of dependent scalar FMAs (bound by their latency; it shows the clock: at
 *     4 cycles per FMA, cycles/FMA below 4 at the nominal 2.6 GHz mean a higher clock).
 * If the two vCPUs were SMT siblings of one physical core, the port-bound loops would
 * take twice the CPU time on two threads; a lower clock with both busy would slow the
 * chain too. x86-64 only (GCC/Clang inline assembly); not built by CMake or CI:
 *   cc -O2 -pthread benches/host/vcpu_probe.c -o target/vcpu_probe && target/vcpu_probe [N] [ROUNDS]
 */
#define _GNU_SOURCE
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <time.h>
static double now(clockid_t c){struct timespec t;clock_gettime(c,&t);return t.tv_sec+1e-9*t.tv_nsec;}
static long N; static int kind;
static void loop512(long n){ __asm__ volatile(
 "vxorpd %%zmm0,%%zmm0,%%zmm0\n vxorpd %%zmm1,%%zmm1,%%zmm1\n vxorpd %%zmm2,%%zmm2,%%zmm2\n vxorpd %%zmm3,%%zmm3,%%zmm3\n"
 "vxorpd %%zmm4,%%zmm4,%%zmm4\n vxorpd %%zmm5,%%zmm5,%%zmm5\n vxorpd %%zmm6,%%zmm6,%%zmm6\n vxorpd %%zmm7,%%zmm7,%%zmm7\n"
 "vxorpd %%zmm8,%%zmm8,%%zmm8\n vxorpd %%zmm9,%%zmm9,%%zmm9\n vxorpd %%zmm10,%%zmm10,%%zmm10\n vxorpd %%zmm11,%%zmm11,%%zmm11\n"
 "vxorpd %%zmm12,%%zmm12,%%zmm12\n vxorpd %%zmm13,%%zmm13,%%zmm13\n"
 "1:\n"
 "vfmadd231pd %%zmm12,%%zmm13,%%zmm0\n vfmadd231pd %%zmm12,%%zmm13,%%zmm1\n vfmadd231pd %%zmm12,%%zmm13,%%zmm2\n vfmadd231pd %%zmm12,%%zmm13,%%zmm3\n"
 "vfmadd231pd %%zmm12,%%zmm13,%%zmm4\n vfmadd231pd %%zmm12,%%zmm13,%%zmm5\n vfmadd231pd %%zmm12,%%zmm13,%%zmm6\n vfmadd231pd %%zmm12,%%zmm13,%%zmm7\n"
 "vfmadd231pd %%zmm12,%%zmm13,%%zmm8\n vfmadd231pd %%zmm12,%%zmm13,%%zmm9\n vfmadd231pd %%zmm12,%%zmm13,%%zmm10\n vfmadd231pd %%zmm12,%%zmm13,%%zmm11\n"
 "dec %0\n jnz 1b\n" : "+r"(n) :: "memory","xmm0","xmm1","xmm2","xmm3","xmm4","xmm5","xmm6","xmm7","xmm8","xmm9","xmm10","xmm11","xmm12","xmm13");}
static void loop256(long n){ __asm__ volatile(
 "vxorpd %%ymm0,%%ymm0,%%ymm0\n vxorpd %%ymm1,%%ymm1,%%ymm1\n vxorpd %%ymm2,%%ymm2,%%ymm2\n vxorpd %%ymm3,%%ymm3,%%ymm3\n"
 "vxorpd %%ymm4,%%ymm4,%%ymm4\n vxorpd %%ymm5,%%ymm5,%%ymm5\n vxorpd %%ymm6,%%ymm6,%%ymm6\n vxorpd %%ymm7,%%ymm7,%%ymm7\n"
 "vxorpd %%ymm8,%%ymm8,%%ymm8\n vxorpd %%ymm9,%%ymm9,%%ymm9\n vxorpd %%ymm10,%%ymm10,%%ymm10\n vxorpd %%ymm11,%%ymm11,%%ymm11\n"
 "vxorpd %%ymm12,%%ymm12,%%ymm12\n vxorpd %%ymm13,%%ymm13,%%ymm13\n"
 "1:\n"
 "vfmadd231pd %%ymm12,%%ymm13,%%ymm0\n vfmadd231pd %%ymm12,%%ymm13,%%ymm1\n vfmadd231pd %%ymm12,%%ymm13,%%ymm2\n vfmadd231pd %%ymm12,%%ymm13,%%ymm3\n"
 "vfmadd231pd %%ymm12,%%ymm13,%%ymm4\n vfmadd231pd %%ymm12,%%ymm13,%%ymm5\n vfmadd231pd %%ymm12,%%ymm13,%%ymm6\n vfmadd231pd %%ymm12,%%ymm13,%%ymm7\n"
 "vfmadd231pd %%ymm12,%%ymm13,%%ymm8\n vfmadd231pd %%ymm12,%%ymm13,%%ymm9\n vfmadd231pd %%ymm12,%%ymm13,%%ymm10\n vfmadd231pd %%ymm12,%%ymm13,%%ymm11\n"
 "dec %0\n jnz 1b\n" : "+r"(n) :: "memory","xmm0","xmm1","xmm2","xmm3","xmm4","xmm5","xmm6","xmm7","xmm8","xmm9","xmm10","xmm11","xmm12","xmm13");}
static void chain(long n){ __asm__ volatile("vxorpd %%xmm0,%%xmm0,%%xmm0\n vxorpd %%xmm1,%%xmm1,%%xmm1\n"
 "1:\n vfmadd231sd %%xmm1,%%xmm1,%%xmm0\n vfmadd231sd %%xmm1,%%xmm1,%%xmm0\n vfmadd231sd %%xmm1,%%xmm1,%%xmm0\n dec %0\n jnz 1b\n":"+r"(n)::"memory","xmm0","xmm1");}
typedef struct {double wall,cpu;} R;
static void *work(void*p){R*r=p; double w=now(CLOCK_MONOTONIC),c=now(CLOCK_THREAD_CPUTIME_ID);
 if(kind==0) loop512(N); else if(kind==1) loop256(N); else chain(N);
 r->wall=now(CLOCK_MONOTONIC)-w; r->cpu=now(CLOCK_THREAD_CPUTIME_ID)-c; return 0;}
int main(int argc,char**argv){N=argc>1?atol(argv[1]):30000000; int rounds=argc>2?atoi(argv[2]):4; const char*nm[]={"AVX-512 FMA, 12 independent","AVX2 FMA, 12 independent","scalar FMA chain (latency)"};
 for(int r=0;r<rounds;r++) for(kind=0;kind<3;kind++){ if(kind==0 && !__builtin_cpu_supports("avx512f")) continue; R one,two[2]; pthread_t t[2]; work(&one);
  for(int i=0;i<2;i++){pthread_create(&t[i],0,work,&two[i]);} for(int i=0;i<2;i++) pthread_join(t[i],0);
  double cyc=one.cpu*2.6e9/(N*(kind==2?3.0:12.0));
  printf("%-30s alone %.3f s CPU (%.2f cycles/FMA at 2.6 GHz) | two at once %.3f + %.3f s CPU, wall %.3f/%.3f -> %.2fx alone's throughput\n",
   nm[kind], one.cpu, cyc, two[0].cpu, two[1].cpu, two[0].wall, two[1].wall, 2*one.wall/(two[0].wall>two[1].wall?two[0].wall:two[1].wall)); fflush(stdout);}
}
