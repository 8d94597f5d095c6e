! Evaluates multigrain's exact DUSTYWAVE through the C interface (multigrain/multigrain.h) and
! checks it against a truth computed here: at t = 0 the wave is its initial condition,
! v = A c_s sin(2 pi x) (A = 1e-4, c_s = 1, L = 1). Then a bad parameter must give a non-zero
! return and a message. Exit code 0 only if both hold.
program check_dustywave
  use iso_c_binding
  implicit none
  interface
    integer(c_int) function mg_analytic_evaluate(problem, params, t, x, n, column, out) &
        bind(c, name="mg_analytic_evaluate")
      import :: c_int, c_char, c_double, c_size_t
      character(kind=c_char), dimension(*), intent(in) :: problem, params, column
      real(c_double), value :: t
      real(c_double), dimension(*), intent(in) :: x
      integer(c_size_t), value :: n
      real(c_double), dimension(*), intent(out) :: out
    end function
    integer(c_int) function mg_error_norms(simulated, exact, n, l1, l2, linf) &
        bind(c, name="mg_error_norms")
      import :: c_int, c_double, c_size_t
      real(c_double), dimension(*), intent(in) :: simulated, exact
      integer(c_size_t), value :: n
      real(c_double), intent(out) :: l1, l2, linf
    end function
    type(c_ptr) function mg_last_error() bind(c, name="mg_last_error")
      import :: c_ptr
    end function
  end interface
  integer, parameter :: n = 5
  real(c_double), parameter :: pi = 3.14159265358979323846_c_double
  real(c_double) :: x(n), exact(n), simulated(n), l1, l2, linf
  integer :: i, rc
  x = [(0.2_c_double * (i - 1), i = 1, n)]
  exact = 1e-4_c_double * sin(2 * pi * x)
  rc = mg_analytic_evaluate("dustywave"//c_null_char, "K=1000"//c_null_char, 0.0_c_double, x, &
                            int(n, c_size_t), "v_g"//c_null_char, simulated)
  if (rc /= 0) then
    print *, "mg_analytic_evaluate failed: ", message()
    stop 1
  end if
  rc = mg_error_norms(simulated, exact, int(n, c_size_t), l1, l2, linf)
  print '(a, es10.3, a, es10.3)', "dustywave v_g at t = 0 against A sin(2 pi x): Linf ", linf, &
                                  ", L1 ", l1
  if (rc /= 0 .or. linf > 1e-18_c_double) stop 1
  rc = mg_analytic_evaluate("dustywave"//c_null_char, "K=-1"//c_null_char, 0.0_c_double, x, &
                            int(n, c_size_t), "v_g"//c_null_char, simulated)
  print '(a, i0, a, a)', "K = -1: return ", rc, ", ", message()
  if (rc == 0) stop 1
contains
  function message() result(text)
    character(len=:), allocatable :: text
    character(kind=c_char), pointer :: chars(:)
    integer :: length, k
    call c_f_pointer(mg_last_error(), chars, [4096])
    length = 0
    do while (chars(length + 1) /= c_null_char)
      length = length + 1
    end do
    allocate(character(len=length) :: text)
    do k = 1, length
      text(k:k) = chars(k)
    end do
  end function
end program
