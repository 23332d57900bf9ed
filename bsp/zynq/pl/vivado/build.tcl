# Builds the PL I/O block's bitstream for a Digilent Zybo Z7-10 with Vivado (not in Debian,
# so not run by this project's CI: docs/pl_io.md says what has been run).
#
#   vivado -mode batch -source bsp/zynq/pl/vivado/build.tcl [-tclargs OUT_DIR]
#   (tools/pl_bitstream.sh does this and checks for Vivado first)
#
# The design: the Zynq PS (processing_system7) with FCLK0 at 50 MHz and its reset, M_AXI_GP0
# through an AXI interconnect to pl_io at 0x43C00000 (4 KiB), pl_io's tick on IRQ_F2P[0],
# and pl_io's pins on Pmods JC, JD and JE (zybo_z7_10.xdc). Writes OUT_DIR/pl_io.bit (for
# make flash-zynq BITSTREAM=...) and OUT_DIR/pl_io.xsa (the hardware description the
# board's FSBL is built from: it carries the PS's clock, DDR and MIO set-up).
#
# The PS's DDR, MIO and clock presets come from Digilent's board files (github.com/Digilent/
# vivado-boards, installed in Vivado's board store); without them the script stops.
set script_dir [file dirname [file normalize [info script]]]
set pl_dir [file dirname $script_dir]
set out_dir [expr {[llength $argv] > 0 ? [lindex $argv 0] : [file join [pwd] build pl_vivado]}]
set board_part digilentinc.com:zybo-z7-10:part0:1.2
set part xc7z010clg400-1

file mkdir $out_dir
create_project -force pl_io [file join $out_dir project] -part $part
if {[llength [get_board_parts -quiet $board_part]] == 0} {
  error "Vivado has no board files for $board_part: install Digilent's vivado-boards first"
}
set_property board_part $board_part [current_project]

# Sources: the block and its include, the pin constraints.
add_files -norecurse [glob [file join $pl_dir *.v]]
add_files -norecurse [file join $pl_dir pl_fastloop_params.vh]
set_property file_type {Verilog Header} [get_files pl_fastloop_params.vh]
set_property include_dirs $pl_dir [current_fileset]
add_files -fileset constrs_1 -norecurse [file join $script_dir zybo_z7_10.xdc]
update_compile_order -fileset sources_1

# The block design.
create_bd_design system
set ps [create_bd_cell -type ip -vlnv xilinx.com:ip:processing_system7 ps7]
apply_bd_automation -rule xilinx.com:bd_rule:processing_system7 \
    -config {make_external "FIXED_IO, DDR" apply_board_preset "1"} $ps
set_property -dict [list \
    CONFIG.PCW_FPGA0_PERIPHERAL_FREQMHZ {50} \
    CONFIG.PCW_USE_M_AXI_GP0 {1} \
    CONFIG.PCW_USE_FABRIC_INTERRUPT {1} \
    CONFIG.PCW_IRQ_F2P_INTR {1} \
    CONFIG.PCW_EN_CLK0_PORT {1} \
    CONFIG.PCW_EN_RST0_PORT {1}] $ps

set pl [create_bd_cell -type module -reference pl_io pl_io_0]
apply_bd_automation -rule xilinx.com:bd_rule:axi4 \
    -config {Master "/ps7/M_AXI_GP0" Clk "/ps7/FCLK_CLK0 (50 MHz)"} [get_bd_intf_pins pl_io_0/s_axi]
connect_bd_net [get_bd_pins pl_io_0/irq_tick] [get_bd_pins ps7/IRQ_F2P]
set_property offset 0x43C00000 [get_bd_addr_segs {ps7/Data/SEG_pl_io_0_reg0}]
set_property range 4K [get_bd_addr_segs {ps7/Data/SEG_pl_io_0_reg0}]
foreach {pin width} {drive_en 6 drive_in1 6 drive_in2 6} {
  create_bd_port -dir O -from [expr {$width - 1}] -to 0 $pin
  connect_bd_net [get_bd_pins pl_io_0/$pin] [get_bd_ports $pin]
}
foreach pin {adc_cs_n adc_sclk adc_din} {
  create_bd_port -dir O $pin
  connect_bd_net [get_bd_pins pl_io_0/$pin] [get_bd_ports $pin]
}
create_bd_port -dir I adc_dout
connect_bd_net [get_bd_ports adc_dout] [get_bd_pins pl_io_0/adc_dout]
validate_bd_design
save_bd_design

set wrapper [make_wrapper -files [get_files system.bd] -top]
add_files -norecurse $wrapper
set_property top system_wrapper [current_fileset]
update_compile_order -fileset sources_1

launch_runs impl_1 -to_step write_bitstream -jobs 2
wait_on_run impl_1
if {[get_property PROGRESS [get_runs impl_1]] != "100%"} {
  error "implementation did not finish: see [file join $out_dir project]"
}
open_run impl_1
report_utilization -file [file join $out_dir utilization.txt]
report_timing_summary -file [file join $out_dir timing.txt]
if {[get_property SLACK [get_timing_paths -max_paths 1 -nworst 1 -setup]] < 0} {
  error "timing not met at 50 MHz: see [file join $out_dir timing.txt]"
}
file copy -force [glob [file join $out_dir project pl_io.runs impl_1 *.bit]] [file join $out_dir pl_io.bit]
write_hw_platform -fixed -include_bit -force [file join $out_dir pl_io.xsa]
puts "pl_io: [file join $out_dir pl_io.bit] and pl_io.xsa written"
